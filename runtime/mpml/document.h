#pragma once

#include "diagnostic.h"
#include "largeblocks.h"
#include "registry.h"
#include "script.h"
#include "sourcemap.h"

#include <QString>
#include <algorithm>
#include <deque>
#include <memory>
#include <memory_resource>
#include <mutex>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

namespace mpml3d {

/// A span of the document's text: UTF-16 indices [begin, end) into Document::text().
using script::Span;

/// One attribute as written: its name, its decoded value and where both stand. Names
/// and values are views into the document (its text, or its pool of decoded strings).
struct Attribute
{
    QStringView name;
    QStringView value; ///< after entity and white-space normalization
    Span nameSpan;
    Span valueSpan;                            ///< the raw value, inside the quotes
    const lang::AttributeSpec *spec = nullptr; ///< null for an unknown attribute

    /// Whether the attribute is named `n`. A known attribute is compared by its spec's
    /// name, which stays in the cache, rather than by the text (far away in a large
    /// document); the two are the same.
    bool isNamed(QStringView n) const
    {
        return lang::sameName(spec ? QStringView(spec->name) : name, n);
    }

    // Parsed forms, by the attribute's registry type (spans are document spans); null
    // when the attribute is of another type or did not parse.
    const script::EventRefs *eventRefs = nullptr;               ///< EventRefList
    const QList<std::pair<QStringView, Span>> *names = nullptr; ///< TaskRefList
    const script::ExprTree *condition = nullptr;                ///< Condition
};

/// A run of character data inside an element: plain text or a CDATA section.
struct TextSegment
{
    qsizetype decodedBegin = 0; ///< where the run starts in Element::text
    Span raw;                   ///< the run in the source (for CDATA: its content only)
    bool verbatim = true;       ///< decoded text equals the raw text (no entity, no CR)
};

/// An element of the document, with its place in the tree and the source. The spans of
/// children, attributes and text runs point into storage the Document owns.
struct Element
{
    QStringView name; ///< the registry's name, or a view into the text for an unknown element
    const lang::ElementSpec *spec = nullptr; ///< null for an unknown element
    int parent = -1;
    int depth = 0;
    std::span<const int> children;
    std::span<const Attribute> attributes;

    Span span;     ///< from '<' of the start tag to after '>' of the end tag
    Span startTag; ///< the start tag
    Span nameSpan; ///< the name in the start tag
    Span endTag;   ///< the end tag; equals the start tag for <empty/>

    QStringView text; ///< the element's own character data (not its children's), concatenated
    std::span<const TextSegment> textSegments;

    const script::Command *command = nullptr; ///< Action: the parsed command (document spans)
    const script::Trigger *trigger = nullptr; ///< Perception: the parsed trigger

    bool is(lang::ElementKind kind) const { return spec && spec->kind == kind; }
    const Attribute *attribute(QStringView name) const;
    QString attributeValue(QStringView name, const QString &fallback = {}) const;
    bool hasNonBlankText() const;
};

/// A parsed MPML3D document: the XML tree with exact source ranges, the parsed command
/// language inside it and the diagnostics of parsing. Immutable once parsed.
class Document
{
public:
    Document() = default;
    /// With room for `arenaBytes` of parsed scripts in the arena's first block.
    explicit Document(size_t arenaBytes) : arena(std::max<size_t>(arenaBytes, 64), largeBlocks()) {}
    Document(const Document &) = delete; // sourceMap views `text`
    Document &operator=(const Document &) = delete;
    ~Document();

    QString fileName;
    QString text; ///< the decoded source; all spans index into it
    /// Line and byte positions of `text`, built on first use (thread-safe): a document
    /// without problems never needs it.
    const SourceMap &sourceMap() const
    {
        std::call_once(m_sourceMapOnce, [this] { m_sourceMap = SourceMap(text); });
        return m_sourceMap;
    }
    /// In document order; elements[0] is the root when parsed.
    PooledVector<Element> elements;
    /// Parse diagnostics (well-formedness, syntax, limits), at most ParseLimits::maxDiagnostics
    /// of them, then one (kMoreDiagnosticsCode) that says how many more there are.
    Diagnostics diagnostics;
    OmittedDiagnostics omittedDiagnostics; ///< those left out of `diagnostics`
    bool wellFormed = false;

    // Storage behind the elements' spans and views. The parsed scripts (commands, their
    // arguments, conditions, references) and decoded texts live in one arena: a document
    // holds tens of thousands of them, and allocating and freeing each on its own heap
    // block costs more than parsing them. The arena's blocks and the large arrays come
    // from largeBlocks().
    std::pmr::monotonic_buffer_resource arena{largeBlocks()};
    PooledVector<Attribute> attributeStore;
    PooledVector<int> childStore;
    PooledVector<TextSegment> segmentStore;
    std::deque<QList<std::pair<QStringView, Span>>> nameListStore;

    /// Moves a parsed script (a Command, Trigger, ExprTree or EventRefs whose lists are in
    /// the arena) into the arena. It is never destroyed one by one: all it holds is arena
    /// memory, released with the arena at once, and now and then a string with escapes
    /// resolved, which `value` must have been given to keepString() for. On a large
    /// script, walking tens of thousands of them to destroy them cost a twentieth of
    /// parsing and validating it, most of it waiting for memory.
    template<typename T> const T *store(T &&value)
    {
        static_assert(std::is_same_v<T, script::Command> || std::is_same_v<T, script::Trigger> ||
                      std::is_same_v<T, script::ExprTree> || std::is_same_v<T, script::EventRefs>);
        return new (arena.allocate(sizeof(T), alignof(T))) T(std::move(value));
    }
    /// Has the destructor release the string `v` owns, if it owns one (see store()).
    void keepString(const script::Value &v)
    {
        if (!v.owned.isNull()) m_ownedStrings.push_back(&const_cast<script::Value &>(v).owned);
    }

    /// Room in the arena for `size` characters (decoded texts; views stay valid).
    QChar *allocateText(qsizetype size)
    {
        return static_cast<QChar *>(
            arena.allocate(size_t(std::max<qsizetype>(size, 1)) * 2, alignof(QChar)));
    }

    int root() const { return elements.empty() ? -1 : 0; }
    const Element &element(int i) const { return elements[size_t(i)]; }

    SourceRange range(Span span) const { return sourceMap().range(span.begin, span.end); }

    /// Maps an index into Element::text (or Attribute::value) to a document index.
    qsizetype textToSource(const Element &e, qsizetype decodedIndex) const;
    qsizetype valueToSource(const Attribute &a, qsizetype decodedIndex) const;
    Span textSpan(const Element &e, Span decoded) const;
    Span valueSpan(const Attribute &a, Span decoded) const;

    /// Elements of one kind, in document order.
    std::vector<int> elementsNamed(QStringView name) const;

private:
    std::vector<QString *> m_ownedStrings; ///< strings held by values in the arena
    mutable std::once_flag m_sourceMapOnce;
    mutable SourceMap m_sourceMap;
};

} // namespace mpml3d
