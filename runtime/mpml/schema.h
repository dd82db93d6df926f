#pragma once

#include "registry.h"

namespace mpml3d {

/// The W3C XML Schema of the dialect, generated from the registry. The checked-in
/// resources/schema/mpml3d.xsd is this output; a test fails when they drift. The schema
/// checks structure and value syntax; references, commands and the languages inside
/// actions are the validator's job.
QByteArray generateXsd(const lang::Registry &registry = lang::Registry::builtin());

} // namespace mpml3d
