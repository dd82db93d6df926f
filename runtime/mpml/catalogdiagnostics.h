#pragma once

// The checks of a gesture catalog (formats/catalogcheck.h) as diagnostics: what
// `mpml3d check gestures.xml` prints and the editor's live check shows for a gestures file.

#include "document.h"
#include "formats/catalogcheck.h"

#include <memory>

namespace mpml3d {

/// A gestures file checked: a Document over its text (no elements: the text and its source
/// map, which the diagnostics' ranges index) and the diagnostics of its catalog checks.
struct CatalogCheck
{
    std::shared_ptr<const Document> document;
    Diagnostics diagnostics;
    OmittedDiagnostics omitted; ///< those left out of `diagnostics`
};

/// Checks the text of a gestures file named `fileName`; the files it names come from `read`
/// (formats::catalogFilesBeside(fileName) for the disk, null: not checked). Each issue
/// becomes a diagnostic with its code and severity, over the word at its line and column;
/// a second place in the same file becomes related information, one in another file (an
/// animation's channel) is named in the message. At most kDiagnosticLimit of them, the first
/// by position, then one that says how many more there are.
CatalogCheck checkCatalogText(const QString &text, const QString &fileName,
                              const formats::CatalogFileReader &read);

} // namespace mpml3d
