#pragma once

// The undo commands of a CatalogDocument. Each holds the minimal text replacements its edit
// makes (in the gestures file and the animation files), computed against the text it is
// pushed on; the undo stack guarantees that redo() and undo() find the text in that state.

#include <QString>
#include <QUndoCommand>

#include <vector>

namespace mpml3d::studio {

class CatalogDocument;
class TextDocument;

/// Replace [position, position + removed.size()) of `text` by `inserted`.
struct TextEdit
{
    TextDocument *text = nullptr;
    qsizetype position = 0;
    QString removed, inserted;
};

/// A structured edit of the catalog: text replacements applied as one change.
class CatalogCommand : public QUndoCommand
{
public:
    /// `edits` must not overlap within one text.
    CatalogCommand(CatalogDocument *document, const QString &description,
                   std::vector<TextEdit> edits);

    void redo() override;
    void undo() override;

    /// The catalog document whose edit this is.
    const CatalogDocument *document() const { return m_document; }
    /// Whether one of its edits is of `text`.
    bool touches(const TextDocument *text) const
    {
        for (const TextEdit &e : m_edits)
            if (e.text == text) return true;
        return false;
    }

protected:
    CatalogDocument *m_document;
    std::vector<TextEdit> m_edits; ///< by text, then by descending position
};

/// Moves one sample in its adverb space. Moves of the same sample merge until a move that
/// commits (the end of a drag), so a drag is one undo step.
class MoveSampleCommand : public CatalogCommand
{
public:
    static constexpr int kId = 0x5a3e;

    MoveSampleCommand(CatalogDocument *document, int gesture, int sample, TextEdit edit,
                      bool commit);

    int id() const override { return kId; }
    bool mergeWith(const QUndoCommand *other) override;

    int gesture() const { return m_gesture; }
    int sample() const { return m_sample; }
    bool isCommitted() const { return m_committed; }
    /// Ends the drag: later moves are a step of their own.
    void commit() { m_committed = true; }

private:
    int m_gesture, m_sample;
    bool m_committed;
};

} // namespace mpml3d::studio
