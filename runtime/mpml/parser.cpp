#include "parser.h"

#include "formats/readfile.h"
#include "largeblocks.h"
#include "xmltext_p.h"

#include "xmltokens_p.h"

#include <QFileInfo>
#include <QStringDecoder>
#include <QXmlStreamReader>

#include <algorithm>
#include <cstring>

namespace mpml3d {

namespace {

using script::Problem;

Diagnostic makeError(const Document &doc, Span span, QString code, QString message)
{
    Diagnostic d;
    d.range = doc.range(span);
    d.severity = Severity::Error;
    d.code = std::move(code);
    d.message = std::move(message);
    return d;
}

std::shared_ptr<const Document> failedDocument(const QString &fileName, const QString &code,
                                               const QString &message)
{
    auto doc = std::make_shared<Document>();
    doc->fileName = fileName;
    Diagnostic d;
    d.code = code;
    d.message = message;
    d.range = {{1, 1, 0}, {1, 1, 0}};
    doc->diagnostics.append(d);
    return doc;
}

bool isXmlSpace(QChar c)
{
    return c == u' ' || c == u'\t' || c == u'\n' || c == u'\r';
}

class Builder
{
public:
    /// `utf8`, when given, is the text's source: the reader reads it rather than
    /// converting the text back to UTF-8. Without it, `encodeText` has the reader read
    /// the text encoded to UTF-8 as it goes (XmlTokenStream). Either way the caller has
    /// made sure that the text declares no other encoding, so that the reader's offsets
    /// are the text's.
    Builder(Document &doc, const lang::Registry &registry, const ParseLimits &limits,
            QByteArrayView utf8 = {}, bool encodeText = false)
        : m_doc(doc), m_registry(registry), m_limits(limits), m_utf8(utf8),
          m_encodeText(encodeText), m_diags(limits.maxDiagnostics)
    {
    }

    void run()
    {
        readXml();
        // The stores no longer grow: point the elements' spans into them.
        for (size_t i = 0; i < m_offsets.size(); ++i) {
            Element &e = m_doc.elements[i];
            const Offsets &o = m_offsets[i];
            e.attributes = std::span<const Attribute>(m_doc.attributeStore)
                               .subspan(o.attributes, e.attributes.size());
            e.children =
                std::span<const int>(m_doc.childStore).subspan(o.children, e.children.size());
            e.textSegments = std::span<const TextSegment>(m_doc.segmentStore)
                                 .subspan(o.segments, e.textSegments.size());
        }
        m_offsets.clear();
        m_offsets.shrink_to_fit();
        // Scripts were parsed element by element as they closed; report in source order.
        m_doc.diagnostics = m_diags.take(&m_doc.omittedDiagnostics);
    }

private:
    void error(Span span, const QString &code, const QString &message)
    {
        m_diags.add(makeError(m_doc, span, code, message));
    }

    /// An element whose end tag has not been read yet.
    struct Open
    {
        int index;
        size_t childBase;   ///< its children's indices start here in m_childScratch
        size_t segmentBase; ///< its text runs start here in m_segmentScratch
        QString pending;    ///< its text, when it is not one verbatim run
        bool usePending = false;
    };

    // Sizes are stored in the spans' extents until run() points them at the stores.
    static void setCount(std::span<const int> &s, size_t n)
    {
        s = {static_cast<const int *>(nullptr), n};
    }
    static void setCount(std::span<const TextSegment> &s, size_t n)
    {
        s = {static_cast<const TextSegment *>(nullptr), n};
    }

    void close(Open &o)
    {
        Element &e = m_doc.elements[size_t(o.index)];
        Offsets &offsets = m_offsets[size_t(o.index)];
        offsets.children = m_doc.childStore.size();
        m_doc.childStore.insert(m_doc.childStore.end(),
                                m_childScratch.begin() + qsizetype(o.childBase),
                                m_childScratch.end());
        setCount(e.children, m_childScratch.size() - o.childBase);
        m_childScratch.resize(o.childBase);
        offsets.segments = m_doc.segmentStore.size();
        const size_t segments = m_segmentScratch.size() - o.segmentBase;
        m_doc.segmentStore.insert(m_doc.segmentStore.end(),
                                  m_segmentScratch.begin() + qsizetype(o.segmentBase),
                                  m_segmentScratch.end());
        setCount(e.textSegments, segments);
        if (o.usePending) {
            QChar *copy = m_doc.allocateText(o.pending.size());
            std::copy(o.pending.cbegin(), o.pending.cend(), copy);
            e.text = QStringView(copy, o.pending.size());
        } else if (segments == 1) {
            const TextSegment &seg = m_segmentScratch[o.segmentBase];
            e.text = QStringView(m_doc.text).sliced(seg.raw.begin, seg.raw.end - seg.raw.begin);
        }
        m_segmentScratch.resize(o.segmentBase);
        // Its scripts now, while the element is fresh in the cache; the spans hold until
        // the stores grow again.
        e.attributes = std::span<const Attribute>(m_doc.attributeStore)
                           .subspan(offsets.attributes, e.attributes.size());
        e.textSegments =
            std::span<const TextSegment>(m_doc.segmentStore).subspan(offsets.segments, segments);
        parseScripts(e);
    }

    void readXml()
    {
        const QString &text = m_doc.text;
        detail::XmlTokenStream tokens(text, m_utf8, m_encodeText, m_limits.maxEntityExpansion,
                                      m_limits.maxAttributes, m_limits.plainXml);
        const size_t expected = size_t(text.size() / 48 + 16);
        m_doc.elements.reserve(expected);
        m_offsets.reserve(expected);
        m_doc.attributeStore.reserve(expected);
        m_doc.childStore.reserve(expected);
        std::vector<Open> stack;
        qsizetype prevEnd = 0;
        bool aborted = false;
        struct ExternalEntity
        {
            QString name, systemId;
            qsizetype after;
        };
        QList<ExternalEntity> externalEntities;
        QString encoding;
        Span encodingSpan;
        while (const detail::XmlToken *token = tokens.next()) {
            const qsizetype end = token->end;
            if (end < prevEnd || end > text.size()) {
                // Cannot happen while reader and text agree on the encoding; never index
                // the text with offsets they disagree on.
                error({prevEnd, prevEnd}, QStringLiteral("xml"),
                      QStringLiteral("the XML reader and the decoded text disagree about the "
                                     "positions in this file; save it as UTF-8"));
                aborted = true;
                tokens.stop();
                break;
            }
            switch (token->type) {
            case QXmlStreamReader::StartDocument:
                encoding = tokens.string(token->string);
                encodingSpan = {0, end};
                break;
            case QXmlStreamReader::StartElement: {
                // The tag starts where the previous token ended, or one before when that
                // was text (which has consumed the '<'): searching forward from there is
                // much shorter than back over the attributes.
                qsizetype lt = text.indexOf(u'<', std::max<qsizetype>(0, prevEnd - 1));
                if (lt < 0 || lt >= end)
                    lt = std::max<qsizetype>(0, text.lastIndexOf(u'<', end - 1));
                Element e;
                const QStringView qname = QStringView(text).sliced(lt + 1, token->nameSize);
                e.spec = m_registry.element(qname);
                e.name = e.spec ? QStringView(e.spec->name) : qname;
                e.parent = stack.empty() ? -1 : stack.back().index;
                e.depth = int(stack.size());
                e.startTag = {lt, end};
                e.span = {lt, end};
                e.nameSpan = {lt + 1, lt + 1 + qname.size()};
                readAttributes(e);
                const int index = int(m_doc.elements.size());
                if (!stack.empty()) m_childScratch.push_back(index);
                m_doc.elements.push_back(std::move(e));
                stack.push_back({index, m_childScratch.size(), m_segmentScratch.size(), {}, false});
                if (int(stack.size()) > m_limits.maxDepth) {
                    error(m_doc.elements.back().startTag, QStringLiteral("too-deep"),
                          QStringLiteral("elements are nested more than %1 levels deep; MPML3D "
                                         "scripts never need that many, so the rest of the file "
                                         "is not read")
                              .arg(m_limits.maxDepth));
                    aborted = true;
                }
                break;
            }
            case QXmlStreamReader::EndElement: {
                if (stack.empty()) break;
                Element &e = m_doc.elements[size_t(stack.back().index)];
                if (end == e.startTag.end && text.at(end - 2) == u'/') {
                    e.endTag = e.startTag; // <empty/>
                } else {
                    const qsizetype lt = std::max<qsizetype>(0, text.lastIndexOf(u'<', end - 1));
                    e.endTag = {lt, end};
                }
                e.span.end = end;
                close(stack.back());
                stack.pop_back();
                break;
            }
            case QXmlStreamReader::Characters: {
                if (stack.empty() || (token->whitespace && !token->cdata)) break;
                Open &o = stack.back();
                TextSegment seg;
                // The reader has already consumed the '<' that ends a run of text.
                if (token->cdata) {
                    // The section starts at prevEnd, or one before when the previous run
                    // of text has consumed its '<'.
                    const qsizetype open =
                        std::max<qsizetype>(0, text.indexOf(QStringLiteral("<![CDATA["),
                                                            std::max<qsizetype>(0, prevEnd - 1)));
                    const qsizetype closing = text.lastIndexOf(QStringLiteral("]]>"), end);
                    seg.raw = {open + 9, std::max(open + 9, closing)};
                } else {
                    seg.raw = {prevEnd, end > prevEnd && text[end - 1] == u'<' ? end - 1 : end};
                }
                const QStringView raw =
                    QStringView(text).sliced(seg.raw.begin, seg.raw.end - seg.raw.begin);
                // Verbatim unless the reader decoded something: an entity or a line end.
                seg.verbatim = raw.size() == token->textSize && !raw.contains(u'\r') &&
                               (token->cdata || !raw.contains(u'&'));
                const size_t runs = m_segmentScratch.size() - o.segmentBase;
                if (!o.usePending && (runs > 0 || !seg.verbatim)) {
                    // From now on the text is built rather than viewed; an earlier run
                    // was a single verbatim one.
                    o.usePending = true;
                    for (size_t k = o.segmentBase; k < m_segmentScratch.size(); ++k) {
                        const TextSegment &prev = m_segmentScratch[k];
                        o.pending +=
                            QStringView(text).sliced(prev.raw.begin, prev.raw.end - prev.raw.begin);
                    }
                }
                if (o.usePending) {
                    seg.decodedBegin = o.pending.size();
                    if (seg.verbatim)
                        o.pending += raw;
                    else if (token->string >= 0)
                        o.pending += tokens.string(token->string); // the reader's decoding
                    else // the run ends where the reader stopped (an invalid character)
                        o.pending += decodeRun(raw, token->cdata).left(token->textSize);
                }
                m_segmentScratch.push_back(seg);
                break;
            }
            case QXmlStreamReader::DTD: {
                qsizetype from = prevEnd;
                while (from < end && isXmlSpace(text[from]))
                    ++from;
                error({from, end}, QStringLiteral("xml-dtd"),
                      QStringLiteral("DOCTYPE declarations are not supported in MPML3D scripts: "
                                     "their entities would be expanded or lost without notice, "
                                     "and external ones are never fetched. Remove the "
                                     "<!DOCTYPE ...> and write the text out"));
                for (int k = 0; k + 1 < token->strings; k += 2)
                    externalEntities.append({tokens.string(token->string + k),
                                             tokens.string(token->string + k + 1), end});
                break;
            }
            case QXmlStreamReader::EntityReference:
                error({prevEnd, end}, QStringLiteral("xml-entity"),
                      QStringLiteral("the entity &%1; is not defined; only &lt; &gt; &amp; "
                                     "&quot; &apos; and character references such as &#233; "
                                     "are allowed")
                          .arg(tokens.string(token->string)));
                break;
            default:
                break;
            }
            prevEnd = end;
            if (aborted) {
                tokens.stop();
                break;
            }
        }
        // Where the reader stopped; what it found after an abort does not count.
        detail::XmlEnd xmlEnd = aborted ? detail::XmlEnd{} : tokens.end();
        if (xmlEnd.attributeFlood >= 0) {
            // The reader stopped before that tag; where it ended then does not count.
            reportAttributeFlood(xmlEnd.attributeFlood);
            aborted = true;
            xmlEnd = {};
        }
        if (xmlEnd.hasError) reportXmlError(xmlEnd, stack);
        // Elements left open by an error keep what was read of them.
        while (!stack.empty()) {
            Element &e = m_doc.elements[size_t(stack.back().index)];
            e.span.end = std::max<qsizetype>(e.span.end, std::min(prevEnd, text.size()));
            e.endTag = {e.span.end, e.span.end};
            close(stack.back());
            stack.pop_back();
        }
        if (!encoding.isEmpty() && encoding.compare(u"UTF-8", Qt::CaseInsensitive) != 0 &&
            encoding.compare(u"UTF8", Qt::CaseInsensitive) != 0 &&
            encoding.compare(u"US-ASCII", Qt::CaseInsensitive) != 0)
            error(encodingSpan, QStringLiteral("encoding"),
                  QStringLiteral("the XML declaration says encoding=\"%1\", but MPML3D scripts are "
                                 "UTF-8: convert the file to UTF-8 and declare encoding=\"UTF-8\"")
                      .arg(encoding));
        // External entities are never fetched; say where their text would have gone.
        for (const ExternalEntity &x : externalEntities) {
            const QString ref = QLatin1Char('&') + x.name + QLatin1Char(';');
            for (qsizetype at = text.indexOf(ref, x.after); at >= 0; at = text.indexOf(ref, at + 1))
                error({at, at + ref.size()}, QStringLiteral("xml-entity"),
                      QStringLiteral("%1 names the external entity '%2', which is never fetched: "
                                     "its text is missing here. Write the text out instead")
                          .arg(ref, x.systemId));
        }
        m_doc.wellFormed = !xmlEnd.hasError && !aborted;
        if (!xmlEnd.hasError && !aborted && m_doc.elements.empty())
            error({0, 0}, QStringLiteral("xml-empty"),
                  QStringLiteral("the file holds no XML element; an MPML3D script starts with "
                                 "<MPML3D version=\"1.0\">"));
    }

    /// A run of text as the reader decodes it, where the reader did not say: line ends
    /// (and, outside CDATA, the predefined entities and character references).
    static QString decodeRun(QStringView raw, bool cdata)
    {
        if (!cdata) return decodeXmlText(raw, false);
        QString out = raw.toString();
        return out.replace(QStringLiteral("\r\n"), QStringLiteral("\n")).replace(u'\r', u'\n');
    }

    /// Reads the attributes from the start tag's text (the reader has checked its syntax),
    /// so that each has exact ranges; values are views, decoded into the pool only when
    /// they hold entities or line ends.
    void readAttributes(Element &e)
    {
        const QString &text = m_doc.text;
        qsizetype i = e.nameSpan.end;
        const qsizetype tagEnd = e.startTag.end;
        m_offsets.push_back({m_doc.attributeStore.size(), 0, 0});
        size_t count = 0;
        for (;;) {
            while (i < tagEnd && isXmlSpace(text[i]))
                ++i;
            if (i >= tagEnd || text[i] == u'/' || text[i] == u'>') break;
            Attribute a;
            const qsizetype nameBegin = i;
            while (i < tagEnd && !isXmlSpace(text[i]) && text[i] != u'=')
                ++i;
            a.nameSpan = {nameBegin, i};
            a.name = QStringView(text).sliced(nameBegin, i - nameBegin);
            // Namespace declarations are the reader's business, not the script's.
            const bool declaration = a.name == u"xmlns" || a.name.startsWith(u"xmlns:");
            while (i < tagEnd && text[i] != u'"' && text[i] != u'\'')
                ++i;
            if (i >= tagEnd) break;
            const QChar quote = text[i];
            const qsizetype valueBegin = i + 1;
            const qsizetype valueEnd = text.indexOf(quote, valueBegin);
            if (valueEnd < 0 || valueEnd >= tagEnd) break;
            a.valueSpan = {valueBegin, valueEnd};
            i = valueEnd + 1;
            if (declaration) continue;
            const QStringView raw = QStringView(text).sliced(valueBegin, valueEnd - valueBegin);
            bool plain = true;
            for (QChar c : raw)
                if (c == u'&' || c == u'\n' || c == u'\r' || c == u'\t') plain = false;
            if (plain) {
                a.value = raw;
            } else {
                QChar *decoded = m_doc.allocateText(raw.size());
                qsizetype n = 0;
                detail::forEachDecoded(raw, true, [&](QChar c, qsizetype) { decoded[n++] = c; });
                a.value = QStringView(decoded, n);
            }
            a.spec = e.spec ? e.spec->attribute(a.name) : nullptr;
            m_doc.attributeStore.push_back(std::move(a));
            ++count;
        }
        e.attributes = {static_cast<const Attribute *>(nullptr), count};
    }

    /// A start tag at `lt` with more than ParseLimits::maxAttributes attributes.
    void reportAttributeFlood(qsizetype lt)
    {
        const QString &text = m_doc.text;
        qsizetype nameEnd = lt + 1;
        while (nameEnd < text.size() && !isXmlSpace(text[nameEnd]))
            ++nameEnd;
        const QStringView name = QStringView(text).sliced(lt + 1, nameEnd - lt - 1);
        error({lt, nameEnd}, QStringLiteral("too-many-attributes"),
              QStringLiteral("<%1> has more than %2 attributes; MPML3D elements have a few, so "
                             "the rest of the file is not read: remove the attributes that do "
                             "not belong to it")
                  .arg(name)
                  .arg(m_limits.maxAttributes));
    }

    void reportXmlError(const detail::XmlEnd &r, const std::vector<Open> &stack)
    {
        const QString &text = m_doc.text;
        const qsizetype at = std::min<qsizetype>(r.offset, text.size());
        // Typographic quotes used as attribute delimiters: name=“value”.
        const qsizetype tagStart =
            std::max<qsizetype>(0, text.lastIndexOf(u'<', std::max<qsizetype>(0, at - 1)));
        bool typographic = false;
        for (qsizetype i = tagStart; i < std::min(text.size(), at + 1); ++i) {
            if (text[i] != u'=') continue;
            qsizetype j = i + 1;
            while (j < text.size() && isXmlSpace(text[j]))
                ++j;
            if (j < text.size() && script::isTypographicQuote(text[j])) {
                qsizetype k = j + 1;
                while (k < text.size() && !script::isTypographicQuote(text[k]) && text[k] != u'>' &&
                       text[k] != u'"' && text[k] != u'\n')
                    ++k;
                Diagnostic d = makeError(m_doc, {j, j + 1}, QStringLiteral("typographic-quote"),
                                         QStringLiteral("typographic quote %1 cannot delimit an "
                                                        "attribute value; use a plain \" quote")
                                             .arg(text[j]));
                Fix fix{QStringLiteral("Replace typographic quotes by plain quotes"), {}};
                fix.edits.append({m_doc.range({j, j + 1}), QStringLiteral("\"")});
                if (k < text.size() && script::isTypographicQuote(text[k]))
                    fix.edits.append({m_doc.range({k, k + 1}), QStringLiteral("\"")});
                d.fix = fix;
                m_diags.add(std::move(d));
                typographic = true;
                break;
            }
        }
        if (typographic) return;
        if (m_doc.elements.empty() && r.error == QXmlStreamReader::PrematureEndOfDocumentError) {
            error({0, 0}, QStringLiteral("xml-empty"),
                  QStringLiteral("the file holds no XML element; an MPML3D script starts with "
                                 "<MPML3D version=\"1.0\">"));
            return;
        }
        QString message = r.errorString;
        if (message.endsWith(u'.')) message.chop(1);
        Diagnostic d = makeError(m_doc, {at, std::min(text.size(), at + 1)}, QStringLiteral("xml"),
                                 QStringLiteral("not well-formed XML: %1").arg(message));
        if (!stack.empty()) {
            const Element &open = m_doc.elements[size_t(stack.back().index)];
            if (message.contains(QStringLiteral("mismatch"))) {
                const qsizetype lt = text.lastIndexOf(u"</", std::max<qsizetype>(0, at - 1));
                if (lt >= 0) {
                    qsizetype gt = text.indexOf(u'>', lt);
                    d.range = m_doc.range({lt, gt < 0 ? at : gt + 1});
                }
                d.message = QStringLiteral("not well-formed XML: this end tag does not match "
                                           "<%1>; close it with </%1> first")
                                .arg(open.name);
                d.related.append({m_doc.range(open.startTag),
                                  QStringLiteral("<%1> opened here").arg(open.name)});
            } else if (message.contains(QStringLiteral("Premature end"))) {
                d.message = QStringLiteral("not well-formed XML: the file ends before <%1> is "
                                           "closed; add </%1>")
                                .arg(open.name);
                d.related.append({m_doc.range(open.startTag),
                                  QStringLiteral("<%1> opened here").arg(open.name)});
            }
        }
        m_diags.add(std::move(d));
    }

    // ---- the command language ----------------------------------------------------------

    template<typename Map> void report(const QList<Problem> &problems, const Map &map)
    {
        for (const Problem &p : problems) {
            const Span s = map(p.span);
            Diagnostic d = makeError(m_doc, s, p.code, p.message);
            if (p.replacement) {
                d.fix = Fix{p.fixTitle, {TextEdit{m_doc.range(s), *p.replacement}}};
                for (const script::Span &more : p.alsoReplace)
                    d.fix->edits.append(TextEdit{m_doc.range(map(more)), *p.replacement});
            }
            m_diags.add(std::move(d));
        }
    }

    template<typename Map> static script::Value mapValue(script::Value v, const Map &map)
    {
        v.span = map(v.span);
        return v;
    }

    /// Rewrites the spans of a parsed condition.
    template<typename Map> static void mapExpr(script::ExprTree &tree, const Map &map)
    {
        for (script::Expr &m : tree.nodes) {
            m.span = map(m.span);
            m.entitySpan = map(m.entitySpan);
            m.stateSpan = map(m.stateSpan);
            m.literal.span = map(m.literal.span);
        }
    }

    /// Maps spans of a decoded string back to the source, building the offset table once.
    class SpanMap
    {
    public:
        /// Records only the places where decoded and raw text shift against each other
        /// (entities, CR LF; tabs and line feeds in attributes keep their length), so
        /// mapping costs nothing for plain values.
        SpanMap(qsizetype rawBegin, QStringView raw,
                std::vector<std::pair<qsizetype, qsizetype>> &scratch)
            : m_begin(rawBegin), m_points(scratch)
        {
            m_points.clear();
            qsizetype decoded = 0;
            for (qsizetype i = 0; i < raw.size();) {
                char32_t cp = 0;
                const qsizetype length = raw[i] == u'&' ? detail::entityAt(raw, i, &cp) : 0;
                if (length) {
                    m_points.push_back({decoded, i});
                    decoded += QChar::requiresSurrogates(cp) ? 2 : 1;
                    i += length;
                    m_points.push_back({decoded, i});
                } else if (raw[i] == u'\r' && i + 1 < raw.size() && raw[i + 1] == u'\n') {
                    m_points.push_back({decoded, i});
                    decoded += 1;
                    i += 2;
                    m_points.push_back({decoded, i});
                } else {
                    ++decoded;
                    ++i;
                }
            }
        }
        qsizetype operator()(qsizetype i) const
        {
            qsizetype decoded = 0, raw = 0;
            for (const auto &[d, r] : m_points) {
                if (d > i) break;
                decoded = d;
                raw = r;
            }
            return m_begin + raw + (i - decoded);
        }

    private:
        qsizetype m_begin;
        std::vector<std::pair<qsizetype, qsizetype>> &m_points; ///< (decoded, raw) from here on
    };

    void parseScripts(Element &e)
    {
        for (size_t k = 0; k < e.attributes.size(); ++k) {
            Attribute &a = const_cast<Attribute &>(e.attributes[k]); // the Builder's own
            if (!a.spec) continue;
            const lang::ValueType type = a.spec->type;
            if (type != lang::ValueType::EventRefList && type != lang::ValueType::TaskRefList &&
                type != lang::ValueType::Condition)
                continue;
            const SpanMap offsets(
                a.valueSpan.begin,
                QStringView(m_doc.text)
                    .sliced(a.valueSpan.begin, a.valueSpan.end - a.valueSpan.begin),
                m_points);
            auto map = [&](Span s) {
                return s.isValid() ? Span{offsets(s.begin), offsets(s.end)} : Span{};
            };
            switch (a.spec->type) {
            case lang::ValueType::EventRefList: {
                auto parsed = script::parseEventRefs(a.value, &m_doc.arena);
                report(parsed.problems, map);
                if (parsed.value) {
                    for (script::EventRef &ref : *parsed.value) {
                        ref.span = map(ref.span);
                        ref.nameSpan = map(ref.nameSpan);
                        ref.indexSpan = map(ref.indexSpan);
                        ref.pointSpan = map(ref.pointSpan);
                    }
                    a.eventRefs = m_doc.store(std::move(*parsed.value));
                }
                break;
            }
            case lang::ValueType::TaskRefList: {
                auto parsed = script::parseNameList(a.value);
                report(parsed.problems, map);
                if (parsed.value) {
                    for (auto &[name, span] : *parsed.value)
                        span = map(span);
                    m_doc.nameListStore.push_back(std::move(*parsed.value));
                    a.names = &m_doc.nameListStore.back();
                }
                break;
            }
            case lang::ValueType::Condition: {
                auto parsed = script::parseCondition(a.value, &m_doc.arena);
                report(parsed.problems, map);
                if (parsed.value) {
                    mapExpr(*parsed.value, map);
                    a.condition = m_doc.store(std::move(*parsed.value));
                    for (const script::Expr &node : a.condition->nodes)
                        m_doc.keepString(node.literal);
                }
                break;
            }
            default:
                break;
            }
        }
        if (!e.spec) return;
        // Element text: one table for the whole text when any run holds entities.
        std::vector<qsizetype> &table = m_table;
        table.clear();
        const bool verbatim = std::all_of(e.textSegments.begin(), e.textSegments.end(),
                                          [](const TextSegment &t) { return t.verbatim; });
        if (!verbatim) {
            table.reserve(size_t(e.text.size() + 1));
            for (const TextSegment &t : e.textSegments) {
                const QStringView raw =
                    QStringView(m_doc.text).sliced(t.raw.begin, t.raw.end - t.raw.begin);
                if (t.verbatim) {
                    for (qsizetype k = 0; k < raw.size(); ++k)
                        table.push_back(t.raw.begin + k);
                } else {
                    detail::forEachDecoded(raw, false, [&](QChar, qsizetype from) {
                        table.push_back(t.raw.begin + from);
                    });
                }
            }
            table.push_back(e.textSegments.empty() ? e.startTag.end
                                                   : e.textSegments.back().raw.end);
        }
        const bool single = verbatim && e.textSegments.size() == 1;
        const qsizetype base = single ? e.textSegments.front().raw.begin : 0;
        auto toSource = [&](qsizetype i) {
            if (single) return base + i;
            if (verbatim) return m_doc.textToSource(e, i);
            return table[size_t(std::clamp<qsizetype>(i, 0, qsizetype(table.size()) - 1))];
        };
        auto map = [&](Span s) {
            return s.isValid() ? Span{toSource(s.begin), toSource(s.end)} : Span{};
        };
        if (e.spec->content == lang::Content::Command) {
            auto parsed = script::parseCommand(e.text, &m_doc.arena);
            if (e.textSegments.empty()) {
                // An empty <Action/>: point at the element itself.
                for (Problem &p : parsed.problems)
                    p.span = {-2, -2};
                report(parsed.problems, [&](Span) { return e.startTag; });
                (void)map;
            } else {
                report(parsed.problems, map);
            }
            if (parsed.value) {
                script::Command &c = *parsed.value;
                c.entitySpan = map(c.entitySpan);
                c.nameSpan = map(c.nameSpan);
                c.argsSpan = map(c.argsSpan);
                c.span = map(c.span);
                for (script::Argument &arg : c.args) {
                    arg.nameSpan = map(arg.nameSpan);
                    arg.span = map(arg.span);
                    arg.value = mapValue(arg.value, map);
                }
                e.command = m_doc.store(std::move(c));
                for (const script::Argument &arg : e.command->args)
                    m_doc.keepString(arg.value);
            }
        } else if (e.spec->content == lang::Content::Trigger) {
            auto parsed = script::parseTrigger(e.text);
            report(parsed.problems, map);
            if (parsed.value) {
                script::Trigger &t = *parsed.value;
                t.functionSpan = map(t.functionSpan);
                t.span = map(t.span);
                t.entity = mapValue(t.entity, map);
                t.state = mapValue(t.state, map);
                t.value = mapValue(t.value, map);
                e.trigger = m_doc.store(std::move(t));
                for (const script::Value *v :
                     {&e.trigger->entity, &e.trigger->state, &e.trigger->value})
                    m_doc.keepString(*v);
            }
        }
    }

    Document &m_doc;
    const lang::Registry &m_registry;
    const ParseLimits &m_limits;
    QByteArrayView m_utf8;
    bool m_encodeText;
    std::vector<int> m_childScratch;
    std::vector<TextSegment> m_segmentScratch;
    /// Per element, where its attributes, children and text runs start in the Document's
    /// stores, until run() points the elements' spans there.
    struct Offsets
    {
        size_t attributes, children, segments;
    };
    PooledVector<Offsets> m_offsets;
    // Scratch space of parseScripts, kept from element to element.
    std::vector<qsizetype> m_table;
    std::vector<std::pair<qsizetype, qsizetype>> m_points;
    DiagnosticCollector m_diags;
};

} // namespace

Parser::Parser(const lang::Registry &registry, ParseLimits limits)
    : m_registry(registry), m_limits(limits)
{
}

/// Whether QXmlStreamReader, given these bytes, reads them as UTF-8: no declaration of
/// another encoding, and none of the NUL bytes by which it would guess UTF-16 or UTF-32.
/// Short files are left to the text: the reader waits for a few bytes before it guesses,
/// and would report a file of one byte as cut short rather than say what is wrong.
/// readsAsUtf8() reads no further than this many bytes into a file.
constexpr qsizetype kEncodingHead = 512;

static bool readsAsUtf8(QByteArrayView bytes)
{
    if (bytes.size() < 64 || bytes.first(4).contains('\0')) return false;
    if (!bytes.startsWith("<?xml")) return true; // no declaration: UTF-8
    const qsizetype close =
        bytes.first(std::min<qsizetype>(kEncodingHead, bytes.size())).indexOf("?>");
    if (close < 0) return false;
    const QByteArrayView declaration = bytes.first(close);
    qsizetype at = declaration.indexOf("encoding");
    if (at < 0) return true;
    at = declaration.indexOf('=', at);
    if (at < 0) return false;
    ++at;
    while (at < declaration.size() && (declaration[at] == ' ' || declaration[at] == '\t' ||
                                       declaration[at] == '\r' || declaration[at] == '\n'))
        ++at;
    if (at >= declaration.size() || (declaration[at] != '"' && declaration[at] != '\''))
        return false;
    const qsizetype end = declaration.indexOf(declaration[at], at + 1);
    if (end < 0) return false;
    const QByteArrayView name = declaration.sliced(at + 1, end - at - 1);
    return name.compare("UTF-8", Qt::CaseInsensitive) == 0 ||
           name.compare("UTF8", Qt::CaseInsensitive) == 0;
}

namespace {

/// The document of `text`, read from `utf8` when given, or from the text encoded as the
/// reader goes with `encodeText` (see Builder).
std::shared_ptr<const Document> buildDocument(const lang::Registry &registry,
                                              const ParseLimits &limits, const QString &text,
                                              const QString &fileName, QByteArrayView utf8,
                                              bool encodeText = false)
{
    // The arena's first block holds what a script of this size usually needs.
    auto doc = std::make_shared<Document>(size_t(text.size()) * 3 + 4096);
    doc->fileName = fileName;
    doc->text = text;
    if (text.size() > limits.maxBytes) {
        doc->diagnostics.append(makeError(*doc, {0, 0}, QStringLiteral("too-large"),
                                          QStringLiteral("the script has %1 characters, more "
                                                         "than the %2 MiB this player reads")
                                              .arg(text.size())
                                              .arg(limits.maxBytes / (1024 * 1024))));
        return doc;
    }
    Builder(*doc, registry, limits, utf8, encodeText).run();
    return doc;
}

} // namespace

std::shared_ptr<const Document> Parser::parseText(const QString &text,
                                                  const QString &fileName) const
{
    // A large text is read as UTF-8 encoded a buffer at a time, as a file would be read:
    // given the text, the reader makes UTF-8 of all of it, and then decodes it all before
    // its first token. It reads a text as UTF-8 whatever its declaration says; only a
    // text that says UTF-8 (or nothing) is given it as bytes.
    constexpr qsizetype readAsBytesFrom = 64 * 1024;
    if (text.size() >= readAsBytesFrom && text.size() <= m_limits.maxBytes &&
        readsAsUtf8(QStringView(text).first(kEncodingHead).toUtf8()))
        return buildDocument(m_registry, m_limits, text, fileName, {}, true);
    return buildDocument(m_registry, m_limits, text, fileName, {});
}

std::shared_ptr<const Document> Parser::parse(const QByteArray &utf8, const QString &fileName) const
{
    auto fail = [&](const QString &code, const QString &message) {
        return failedDocument(fileName, code, message);
    };
    if (utf8.size() > m_limits.maxBytes)
        return fail(QStringLiteral("too-large"),
                    QStringLiteral("the file has %1 bytes, more than the %2 MiB this player reads")
                        .arg(utf8.size())
                        .arg(m_limits.maxBytes / (1024 * 1024)));
    QByteArrayView bytes(utf8);
    if (bytes.startsWith("\xEF\xBB\xBF")) bytes = bytes.sliced(3);
    if (bytes.startsWith("\xFF\xFE") || bytes.startsWith("\xFE\xFF"))
        return fail(QStringLiteral("encoding"),
                    QStringLiteral("the file is UTF-16; MPML3D scripts are UTF-8: save it as "
                                   "UTF-8"));
    const bool utf8Source = readsAsUtf8(bytes);
    // Decoded into room for as many UTF-16 units as there are bytes (at most that many);
    // the room of a large script is backed by huge pages, as the document's arrays are.
    QStringDecoder decoder(QStringDecoder::Utf8, QStringDecoder::Flag::Stateless);
    QString text(bytes.size(), Qt::Uninitialized);
    adviseHugePages(text.data(), size_t(text.size()) * sizeof(QChar));
    text.resize(decoder.appendToBuffer(text.data(), bytes) - text.constData());
    if (decoder.hasError()) {
        // Find the first invalid sequence to point at it.
        const qsizetype at = text.indexOf(QChar::ReplacementCharacter);
        auto doc = std::make_shared<Document>();
        doc->fileName = fileName;
        doc->text = text;
        const Span s{std::max<qsizetype>(0, at), std::max<qsizetype>(0, at) + 1};
        doc->diagnostics.append(makeError(*doc, s, QStringLiteral("encoding"),
                                          QStringLiteral("invalid UTF-8 byte sequence; MPML3D "
                                                         "scripts are UTF-8: save the file as "
                                                         "UTF-8")));
        return doc;
    }
    return buildDocument(m_registry, m_limits, text, fileName,
                         utf8Source ? bytes : QByteArrayView());
}

namespace {

/// Whether UTF-8 bytes that end in `tail` (their last bytes, at most 3) end inside a
/// character: a lead byte that the bytes after it do not complete. A stateful decoder
/// holds such bytes back, where a decoder given the whole text reports them.
bool endsInsideCharacter(QByteArrayView tail)
{
    for (qsizetype k = 1; k <= tail.size(); ++k) {
        const auto c = uchar(tail[tail.size() - k]);
        if ((c & 0xC0) == 0x80) continue; // a continuation byte
        const qsizetype length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
        return length > k;
    }
    return false;
}

} // namespace

std::shared_ptr<const Document> Parser::parseFile(const QString &path) const
{
    // The file is decoded as it is read, a chunk at a time, straight into the document's
    // text, and the XML reader reads that text encoded back to UTF-8 as it goes (the
    // file's own bytes, as they were valid UTF-8): no copy of the whole file is made
    // beside the text. Its first bytes decide, as in parse(), whether the reader may read
    // it as UTF-8. What parse() refuses (UTF-16, invalid UTF-8) is read again and handed
    // to it, for its diagnostics.
    constexpr qint64 chunkBytes = 64 * 1024;
    QString text;
    qsizetype used = 0;
    QStringDecoder decoder(QStringDecoder::Utf8);
    QByteArray head; // the first bytes, until there are enough of them to judge
    bool headDone = false, refused = false, utf8Source = false;
    char tail[3];
    qsizetype tailSize = 0;
    auto decode = [&](QByteArrayView bytes) {
        if (bytes.isEmpty()) return;
        const qsizetype room = decoder.requiredSpace(bytes.size());
        if (used + room > text.size()) {
            text.resize(std::max(used + room, text.size() * 2));
            if (used == 0) adviseHugePages(text.data(), size_t(text.size()) * sizeof(QChar));
        }
        used = decoder.appendToBuffer(text.data() + used, bytes) - text.constData();
        const qsizetype keep = std::min<qsizetype>(3, bytes.size());
        if (keep < 3) { // shift the older tail bytes along
            const qsizetype old = std::min<qsizetype>(tailSize, 3 - keep);
            std::memmove(tail, tail + tailSize - old, size_t(old));
            tailSize = old;
        } else {
            tailSize = 0;
        }
        std::memcpy(tail + tailSize, bytes.data() + bytes.size() - keep, size_t(keep));
        tailSize += keep;
    };
    auto finishHead = [&] {
        headDone = true;
        QByteArrayView bytes(head);
        if (bytes.startsWith("\xEF\xBB\xBF")) bytes = bytes.sliced(3);
        if (bytes.startsWith("\xFF\xFE") || bytes.startsWith("\xFE\xFF")) {
            refused = true;
            return;
        }
        utf8Source = readsAsUtf8(bytes);
        decode(bytes);
        head = {};
    };
    const formats::FileRead r = formats::readFileChunked(
        path, m_limits.maxBytes, chunkBytes,
        [&](qint64 size) {
            // Room for as many UTF-16 units as there are bytes (at most that many),
            // backed by huge pages for a large script as the document's arrays are.
            if (size <= 0) return;
            text = QString(qsizetype(size) + 16, Qt::Uninitialized);
            adviseHugePages(text.data(), size_t(text.size()) * sizeof(QChar));
        },
        [&](QByteArrayView chunk) {
            if (refused) return;
            if (headDone) {
                decode(chunk);
                return;
            }
            head.append(chunk);
            // Past the byte order mark, as much as readsAsUtf8() reads.
            if (head.size() >= 3 + kEncodingHead) finishHead();
        });
    if (r.status == formats::FileRead::Status::TooLarge)
        return failedDocument(path, QStringLiteral("too-large"),
                              formats::tooLargeMessage(m_limits.maxBytes));
    if (!r.ok())
        return failedDocument(path, QStringLiteral("io"),
                              QStringLiteral("cannot read the file: %1").arg(r.error));
    if (!headDone) finishHead();
    if (refused || decoder.hasError() || endsInsideCharacter(QByteArrayView(tail, tailSize)))
        return parseWholeFile(path);
    text.resize(used);
    return buildDocument(m_registry, m_limits, text, path, {}, utf8Source);
}

std::shared_ptr<const Document> Parser::parseWholeFile(const QString &path) const
{
    formats::FileRead r = formats::readFileBounded(path, m_limits.maxBytes);
    if (r.status == formats::FileRead::Status::TooLarge)
        return failedDocument(path, QStringLiteral("too-large"),
                              formats::tooLargeMessage(m_limits.maxBytes));
    if (!r.ok())
        return failedDocument(path, QStringLiteral("io"),
                              QStringLiteral("cannot read the file: %1").arg(r.error));
    return parse(r.bytes, path);
}

} // namespace mpml3d
