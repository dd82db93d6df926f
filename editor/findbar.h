#pragma once

#include <QWidget>

class QCheckBox;
class QLabel;
class QLineEdit;

namespace mpml3d::editor {

class ScriptEditor;

/// Find and replace in the current document (Ctrl+F, F3 / Shift+F3, Escape closes): plain
/// text or a regular expression, case, whole words; Replace, Replace all (one undo step).
class FindBar : public QWidget
{
    Q_OBJECT

public:
    explicit FindBar(QWidget *parent = nullptr);
    void setEditor(ScriptEditor *editor) { m_editor = editor; }
    /// Shows the bar with the editor's selection as the text to find.
    void open();
    bool findNext(bool forward = true);
    bool replaceOne();
    int replaceAll();
    void setFindText(const QString &text);
    void setReplaceText(const QString &text);
    void setOptions(bool caseSensitive, bool wholeWords, bool regularExpression);

protected:
    void keyPressEvent(QKeyEvent *e) override;

private:
    bool find(bool forward, bool wrap);
    ScriptEditor *m_editor = nullptr;
    QLineEdit *m_find, *m_replace;
    QCheckBox *m_case, *m_word, *m_regex;
    QLabel *m_status;
};

} // namespace mpml3d::editor
