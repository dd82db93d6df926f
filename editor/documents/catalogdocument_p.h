#pragma once

// Private to the documents library: what a CatalogDocument holds of each animation file
// (catalogdocument.cpp edits it, catalogfiles.cpp reads and writes its file).

#include "documents/catalogdocument.h"
#include "documents/xmlspans.h"

namespace mpml3d::studio {

struct CatalogDocument::Animation
{
    TextDocument text;
    QString saved;              ///< the text on disk, as far as the document knows
    bool fromDisk = false;      ///< read from its file (loadAnimationFiles); saveFiles writes it
    QByteArray diskBytes;       ///< what the file held when last read or written
    bool bom = false;           ///< the file starts with a UTF-8 byte order mark (kept on save)
    bool changedOnDisk = false; ///< changed there while its text here was modified
    std::vector<anim::Phase> phases;
    std::shared_ptr<const anim::Clip> clip; ///< as the text last read (its tracks not bound)
    formats::FormatError error;
    bool read = false; ///< the text has read once: phases are the last good ones
    XmlSpans xml;      ///< of the current text; empty when it does not read
    std::vector<int> phaseElements;
};

} // namespace mpml3d::studio
