#pragma once

#include "registry.h"

namespace mpml3d {

/// The language reference (Markdown) generated from the registry: every element,
/// attribute, entity type, command, property and built-in state, with examples, and the
/// registry's topics. resources/doc/language-reference.md is this output.
QByteArray generateReference(const lang::Registry &registry = lang::Registry::builtin());

} // namespace mpml3d
