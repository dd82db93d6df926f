#pragma once

#include <QList>
#include <QString>

#include <memory>

namespace mpml3d {
class Document;
class ResourceLocator;
namespace formats {
class ResourceCache;
}
namespace plot {
class Plot;
}
} // namespace mpml3d

namespace mpml3d::editor {

/// One completion proposal.
struct CompletionItem
{
    enum class Kind { Element, Attribute, Value, Entity, Command, Argument, Gesture, Name, State };
    QString label;  ///< what the list shows and what is typed to filter it
    QString insert; ///< what replaces the prefix (may differ: a command with parentheses)
    QString detail; ///< a signature or a one-line doc
    Kind kind = Kind::Value;
};

/// The proposals at a place in the text: they replace [begin, offset) (UTF-16 indices).
struct Completion
{
    qsizetype begin = -1;
    QString prefix;
    QList<CompletionItem> items;
    bool empty() const { return items.isEmpty(); }
};

/// One place where a name of the document stands: its definition (the name attribute of
/// an Entity, StateParameter, Task, Perception or named action) or a use of it (a command's
/// entity, an argument, a sync reference, a trigger, a condition, a manager, a binding).
/// Occurrences with the same key name the same thing: the plot resolved them to it.
struct Occurrence
{
    QString key;   ///< what it resolves to: "entity:yuki", "state:yuki.arousal", "name:intro"
    QString label; ///< for lists: "entity yuki", "state yuki.arousal", "task intro"
    qsizetype begin = 0, end = 0; ///< UTF-16 indices into the document's text
    bool definition = false;
};

/// The plot's references as occurrences, in document order: every use of a name that
/// resolves, and every definition. A use that does not resolve (a typo) has none.
QList<Occurrence> occurrences(const plot::Plot &plot);
/// The occurrence at a UTF-16 index, if any.
const Occurrence *occurrenceAt(const QList<Occurrence> &all, qsizetype index);

/// What the editor knows of the language at a place in a script that may not even be
/// well-formed while it is typed: completion and hover docs, from the language registry
/// and the names the document declares (entities, tasks, perceptions, actions, states)
/// and the gesture catalogs of its characters. The names come from `names`, the last
/// document that was checked (it may be a few keystrokes old).
class LanguageService
{
public:
    /// `resources` null: the default character folders (looked up once, here). Gesture
    /// names, adverbs and phases come from `cache` (catalog outlines, no meshes or
    /// keyframes; null: a cache of the service's own), so a saved catalog is offered at
    /// the next completion.
    explicit LanguageService(const ResourceLocator *resources = nullptr,
                             formats::ResourceCache *cache = nullptr);

    /// Completion at UTF-16 index `offset` of `text`: element names after '<' (those the
    /// enclosing element allows), attribute names in a tag, attribute values (enums,
    /// booleans, entity names, sync references in startOn/stopOn), and in command text
    /// entity names, the commands of the entity's type with their signatures, gesture
    /// names and adverbs from its catalog, gaze targets and state names.
    Completion complete(const QString &text, qsizetype offset,
                        const std::shared_ptr<const Document> &names) const;

    /// The docs of what stands at `offset`: an element, an attribute or a command (with
    /// its signature), a gesture of a catalog. Plain text; empty if nothing.
    QString docsAt(const QString &text, qsizetype offset,
                   const std::shared_ptr<const Document> &names) const;

private:
    std::shared_ptr<const ResourceLocator> m_ownResources;
    const ResourceLocator *m_resources;
    std::shared_ptr<formats::ResourceCache> m_ownCache;
    formats::ResourceCache *m_cache;
};

} // namespace mpml3d::editor
