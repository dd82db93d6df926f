#pragma once

#include <QString>

namespace mpml3d::editor {

/// What F1 at a place in a script asks about.
struct HelpTopic
{
    enum class Kind {
        None,      ///< nothing in particular: the reference from its start
        Element,   ///< `name` is an element's name (<Task, </Task>)
        Attribute, ///< `name` is an attribute of `element`
        Command,   ///< `name` is a command (speak in ken.speak(...)); `element` the word
                   ///< before the dot (an entity or type name)
        Word,      ///< any other name (a state, a property, a function): looked up in the
                   ///< reference's tables
    };
    Kind kind = Kind::None;
    QString name;
    QString element;
};

/// The topic at `offset` (a QString index) in `text`.
HelpTopic helpTopicAt(const QString &text, qsizetype offset);

} // namespace mpml3d::editor
