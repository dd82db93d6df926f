#pragma once

#include <QObject>
#include <QString>
#include <QUndoStack>

namespace mpml3d::studio {

/// Text with one undo history: every change, typed or structured, is a command on undoStack().
///
/// Positions and lengths are in UTF-16 code units (QChar), as QString and QScintilla's
/// character positions count them. A range that reaches past the text is clipped to it (and
/// a warning logged): no call crashes on a stale position.
class TextDocument : public QObject
{
    Q_OBJECT
public:
    explicit TextDocument(QObject *parent = nullptr);
    ~TextDocument() override;

    const QString &text() const;
    QUndoStack *undoStack();

    /// Replaces [position, position + removed) (UTF-16) with `inserted` as one undo command;
    /// consecutive typing (adjacent inserts, or backspaces, within one word) merges into one.
    /// Typing is an insert of one character without a removal, or the removal of one
    /// character without an insert; it merges into the command before it when that one is
    /// typing of the same kind, the position continues it, and every character involved is a
    /// letter, a digit or '_'. A replacement that changes nothing pushes no command.
    void replace(qsizetype position, qsizetype removed, const QString &inserted);
    /// Loads text without an undo step (opening, reloading): clears the history and emits
    /// reset() (not contentsChanged()).
    void resetText(const QString &text);
    /// Applies a replacement without pushing a command: for QUndoCommands that edit the text
    /// (their redo() and undo()). Emits contentsChanged() when something changed.
    void apply(qsizetype position, qsizetype removed, const QString &inserted);

    /// The undo command id of a typing or replace command (QUndoCommand::id()).
    static constexpr int kTextCommandId = 0x7e47;

Q_SIGNALS:
    /// After every change (commands, undo and redo included): what the views mirror. The
    /// text from `position` on had `removed` code units replaced by `added` new ones.
    void contentsChanged(qsizetype position, qsizetype removed, qsizetype added);
    /// After resetText(): the whole text is new.
    void reset();

private:
    QString m_text;
    QUndoStack m_undoStack;
};

} // namespace mpml3d::studio
