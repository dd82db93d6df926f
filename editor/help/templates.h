#pragma once

#include <QList>
#include <QString>

namespace mpml3d::editor {

/// A starting point that File > New from Template offers.
struct DocumentTemplate
{
    QString title; ///< the menu's text, e.g. "One Agent and a User"
    QString text;  ///< the new untitled document's text
};

/// The templates, in menu order: an empty presentation, one agent and a user, a gesture
/// catalog. The presentations check without errors against the shipped mannequin.
const QList<DocumentTemplate> &documentTemplates();

} // namespace mpml3d::editor
