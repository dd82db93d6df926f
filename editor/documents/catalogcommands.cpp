#include "catalogcommands.h"

#include "catalogdocument.h"

#include <algorithm>

namespace mpml3d::studio {

CatalogCommand::CatalogCommand(CatalogDocument *document, const QString &description,
                               std::vector<TextEdit> edits)
    : m_document(document), m_edits(std::move(edits))
{
    setText(description);
    std::stable_sort(m_edits.begin(), m_edits.end(), [](const TextEdit &a, const TextEdit &b) {
        if (a.text != b.text) return std::less<TextDocument *>()(a.text, b.text);
        return a.position > b.position;
    });
}

// Applied from the end of each text, an edit does not move the ones before it; undone from
// the start, each finds its own replacement where it put it.
void CatalogCommand::redo()
{
    m_document->applyEdits(m_edits, false);
}

void CatalogCommand::undo()
{
    m_document->applyEdits(m_edits, true);
}

MoveSampleCommand::MoveSampleCommand(CatalogDocument *document, int gesture, int sample,
                                     TextEdit edit, bool commit)
    : CatalogCommand(document, QObject::tr("Move Sample"), {std::move(edit)}), m_gesture(gesture),
      m_sample(sample), m_committed(commit)
{
}

bool MoveSampleCommand::mergeWith(const QUndoCommand *other)
{
    const auto *next = static_cast<const MoveSampleCommand *>(other);
    if (m_committed || next->m_document != m_document || next->m_gesture != m_gesture ||
        next->m_sample != m_sample || m_edits.size() != 1 || next->m_edits.size() != 1)
        return false;
    TextEdit &mine = m_edits.front();
    const TextEdit &theirs = next->m_edits.front();
    if (theirs.text != mine.text || theirs.position != mine.position ||
        theirs.removed != mine.inserted)
        return false;
    mine.inserted = theirs.inserted;
    m_committed = next->m_committed;
    // Dragged back to where it started: nothing to undo (the stack drops the command).
    setObsolete(mine.inserted == mine.removed);
    return true;
}

} // namespace mpml3d::studio
