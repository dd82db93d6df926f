#pragma once

#include "document.h"

#include <QByteArray>

namespace mpml3d {

/// Limits that keep hostile or broken input from hanging or exhausting the machine.
struct ParseLimits
{
    qsizetype maxBytes = 64 * 1024 * 1024; ///< larger files are refused
    int maxDepth = 256;                    ///< element nesting
    int maxEntityExpansion = 4096;         ///< characters one entity may expand to
    /// Attributes of one element: a start tag with more is refused before the XML reader
    /// reads it (the reader's checks take time in the square of the count).
    int maxAttributes = 1024;
    /// Diagnostics of one file: the first by position, then one that says how many more
    /// there are (DiagnosticCollector).
    qsizetype maxDiagnostics = kDiagnosticLimit;
    /// Whether a text in the plain XML that scripts are written in (ASCII names, no
    /// namespaces, DOCTYPE, CDATA or processing instructions, well-formed) is read by the
    /// parser's own reader, which gives the tokens QXmlStreamReader gives for it in a
    /// fraction of the time. Every other text, and every text with `plainXml` off (for
    /// differential tests), is read by QXmlStreamReader. The document is the same either
    /// way.
    bool plainXml = true;
};

/// Parses MPML3D source text into a Document: XML well-formedness (QXmlStreamReader, or
/// for plain XML a reader of its own that gives the same tokens: ParseLimits::plainXml),
/// exact ranges of elements, attributes and text, and the command language inside
/// actions, perceptions and reference attributes. Never throws; problems become
/// Document::diagnostics. The registry decides which attributes and contents are parsed
/// as commands, triggers, conditions and sync references. A parse runs on the calling
/// thread only, and parsers on different threads do not wait for each other.
class Parser
{
public:
    explicit Parser(const lang::Registry &registry = lang::Registry::builtin(),
                    ParseLimits limits = {});

    /// Parses UTF-8 bytes (a leading byte order mark is skipped).
    std::shared_ptr<const Document> parse(const QByteArray &utf8, const QString &fileName) const;
    /// Parses already decoded text.
    std::shared_ptr<const Document> parseText(const QString &text, const QString &fileName) const;
    /// Reads and parses a file; an unreadable file gives a document with one error.
    std::shared_ptr<const Document> parseFile(const QString &path) const;

private:
    /// parseFile() by way of parse(): the whole file read into memory first.
    std::shared_ptr<const Document> parseWholeFile(const QString &path) const;

    const lang::Registry &m_registry;
    ParseLimits m_limits;
};

/// Decodes XML character data or an attribute value as a parser does (predefined and
/// character entities, line ends, and for attributes white space to spaces). `map`, when
/// given, receives for each decoded index the raw index it came from, plus one entry for
/// the end. Unknown entities are copied verbatim.
QString decodeXmlText(QStringView raw, bool attribute, std::vector<qsizetype> *map = nullptr);

} // namespace mpml3d
