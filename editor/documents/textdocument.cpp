#include "textdocument.h"

#include <QDebug>
#include <QUndoCommand>

#include <algorithm>

namespace mpml3d::studio {

namespace {

bool isWordText(const QString &s)
{
    if (s.isEmpty()) return false;
    return std::all_of(s.begin(), s.end(),
                       [](QChar c) { return c.isLetterOrNumber() || c == u'_'; });
}

/// One replacement of the text, and typing merged into it.
class ReplaceCommand : public QUndoCommand
{
public:
    ReplaceCommand(TextDocument *document, qsizetype position, QString removed, QString inserted)
        : m_document(document), m_position(position), m_removed(std::move(removed)),
          m_inserted(std::move(inserted)),
          m_typing((m_removed.isEmpty() && m_inserted.size() == 1) ||
                   (m_inserted.isEmpty() && m_removed.size() == 1))
    {
        setText(m_removed.isEmpty() ? QObject::tr("Typing") : QObject::tr("Replace"));
    }

    int id() const override { return TextDocument::kTextCommandId; }
    void redo() override { m_document->apply(m_position, m_removed.size(), m_inserted); }
    void undo() override { m_document->apply(m_position, m_inserted.size(), m_removed); }

    bool mergeWith(const QUndoCommand *command) override
    {
        const auto *next = static_cast<const ReplaceCommand *>(command);
        if (next->m_document != m_document || !m_typing) return false;
        const bool inserting = m_removed.isEmpty() && isWordText(m_inserted);
        const bool deleting = m_inserted.isEmpty() && isWordText(m_removed);
        if (inserting && next->m_removed.isEmpty() && next->m_inserted.size() == 1 &&
            isWordText(next->m_inserted) && next->m_position == m_position + m_inserted.size()) {
            m_inserted += next->m_inserted;
            return true;
        }
        if (deleting && next->m_inserted.isEmpty() && next->m_removed.size() == 1 &&
            isWordText(next->m_removed)) {
            if (next->m_position == m_position - 1) { // backspace
                m_removed.prepend(next->m_removed);
                m_position = next->m_position;
                return true;
            }
            if (next->m_position == m_position) { // delete key
                m_removed += next->m_removed;
                return true;
            }
        }
        return false;
    }

private:
    TextDocument *m_document;
    qsizetype m_position;
    QString m_removed, m_inserted;
    bool m_typing; ///< began as one typed character: only typing merges
};

} // namespace

TextDocument::TextDocument(QObject *parent) : QObject(parent) {}

TextDocument::~TextDocument() = default;

const QString &TextDocument::text() const
{
    return m_text;
}

QUndoStack *TextDocument::undoStack()
{
    return &m_undoStack;
}

static void clip(const QString &text, qsizetype &position, qsizetype &removed)
{
    if (position < 0 || removed < 0 || position > text.size() || removed > text.size() - position) {
        qWarning("TextDocument: range %lld+%lld clipped to the text's %lld characters",
                 qlonglong(position), qlonglong(removed), qlonglong(text.size()));
        position = std::clamp<qsizetype>(position, 0, text.size());
        removed = std::clamp<qsizetype>(removed, 0, text.size() - position);
    }
}

void TextDocument::replace(qsizetype position, qsizetype removed, const QString &inserted)
{
    clip(m_text, position, removed);
    const QString old = m_text.mid(position, removed);
    if (old == inserted) return;
    m_undoStack.push(new ReplaceCommand(this, position, old, inserted));
}

void TextDocument::resetText(const QString &text)
{
    m_undoStack.clear();
    m_text = text;
    Q_EMIT reset();
}

void TextDocument::apply(qsizetype position, qsizetype removed, const QString &inserted)
{
    clip(m_text, position, removed);
    if (removed == 0 && inserted.isEmpty()) return;
    m_text.replace(position, removed, inserted);
    Q_EMIT contentsChanged(position, removed, inserted.size());
}

} // namespace mpml3d::studio
