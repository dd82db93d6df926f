#pragma once

// Internal to the parser: the plain XML that scripts are written in, read without
// QXmlStreamReader.

#include "xmltokens_p.h"

#include <QString>
#include <QStringView>

#include <vector>

namespace mpml3d::detail {

/// Reads the plain subset of XML into the tokens QXmlStreamReader gives for it (types,
/// offsets, lengths, decoded text; XmlToken), in a fraction of the reader's time: one
/// loop over the characters, where the reader decodes, copies and checks each one in
/// several steps.
///
/// The subset: an optional XML declaration of version 1.0 in UTF-8 (optionally
/// standalone), then one element with comments and white space around it; elements and
/// attributes with ASCII names and no namespace prefix or declaration, at most
/// `maxAttributes` distinct attributes per tag; text and attribute values of valid XML
/// characters with the predefined entities and character references; comments. Anything
/// else (a DOCTYPE, CDATA, a processing instruction, a namespace, a name outside ASCII,
/// and every well-formedness error) leaves the subset: next() then returns false and
/// failed() says so, and the caller reads the text with QXmlStreamReader, which reads
/// all of XML and words the errors. accepts() reads a whole text to tell in advance.
class PlainXml
{
public:
    PlainXml(QStringView text, int maxAttributes, bool decode = true)
        : m_s(text), m_maxAttributes(maxAttributes), m_decode(decode)
    {
    }

    /// Whether all of `text` is in the subset: then reading it token by token gives,
    /// for each token, what QXmlStreamReader gives.
    static bool accepts(QStringView text, int maxAttributes);

    /// The next token into `t`, its strings appended to `strings` (XmlToken::string
    /// indexes them); false after the last token or where the text leaves the subset.
    /// Without `decode`, decoded texts are left out (for accepts()).
    bool next(XmlToken &t, std::vector<QString> &strings);
    bool failed() const { return m_failed; }

private:
    enum class Phase { Start, Prolog, Content, Epilog, Done };

    bool fail()
    {
        m_failed = true;
        return false;
    }
    bool declaration(XmlToken &t, std::vector<QString> &strings);
    bool markup(XmlToken &t);
    bool comment(XmlToken &t);
    bool startTag(XmlToken &t);
    bool endTag(XmlToken &t);
    bool characters(XmlToken &t, std::vector<QString> &strings);
    /// The reference at m_s[i] ('&'): its length, and the code point in `cp`; 0 if it
    /// is not a predefined entity or a valid character reference.
    qsizetype reference(qsizetype i, char32_t &cp) const;
    /// The ASCII name at m_s[i]: its length, or 0.
    qsizetype name(qsizetype i) const;
    qsizetype skipSpace(qsizetype i) const;

    QStringView m_s;
    qsizetype m_i = 0;
    int m_maxAttributes;
    bool m_decode;
    bool m_failed = false;
    Phase m_phase = Phase::Start;
    bool m_pendingEnd = false; ///< an empty element's EndElement comes next
    std::vector<QStringView> m_open;
    std::vector<QStringView> m_names; ///< the attribute names of the tag being read
};

} // namespace mpml3d::detail
