#include "findbar.h"

#include "editor/scripteditor.h"

#include <QCheckBox>
#include <QGridLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>

namespace mpml3d::editor {

FindBar::FindBar(QWidget *parent) : QWidget(parent)
{
    m_find = new QLineEdit;
    m_find->setPlaceholderText(tr("Find"));
    m_replace = new QLineEdit;
    m_replace->setPlaceholderText(tr("Replace with"));
    m_case = new QCheckBox(tr("Case"));
    m_word = new QCheckBox(tr("Whole words"));
    m_regex = new QCheckBox(tr("Regular expression"));
    m_status = new QLabel;
    auto *next = new QPushButton(tr("Next"));
    auto *previous = new QPushButton(tr("Previous"));
    auto *replace = new QPushButton(tr("Replace"));
    auto *all = new QPushButton(tr("Replace all"));
    auto *close = new QPushButton(tr("Close"));
    auto *grid = new QGridLayout(this);
    grid->setContentsMargins(4, 2, 4, 2);
    grid->addWidget(m_find, 0, 0);
    grid->addWidget(next, 0, 1);
    grid->addWidget(previous, 0, 2);
    grid->addWidget(m_case, 0, 3);
    grid->addWidget(m_word, 0, 4);
    grid->addWidget(m_regex, 0, 5);
    grid->addWidget(close, 0, 6);
    grid->addWidget(m_replace, 1, 0);
    grid->addWidget(replace, 1, 1);
    grid->addWidget(all, 1, 2);
    grid->addWidget(m_status, 1, 3, 1, 4);
    grid->setColumnStretch(0, 1);
    connect(m_find, &QLineEdit::returnPressed, this, [this] { findNext(true); });
    connect(m_replace, &QLineEdit::returnPressed, this, &FindBar::replaceOne);
    connect(next, &QPushButton::clicked, this, [this] { findNext(true); });
    connect(previous, &QPushButton::clicked, this, [this] { findNext(false); });
    connect(replace, &QPushButton::clicked, this, &FindBar::replaceOne);
    connect(all, &QPushButton::clicked, this, &FindBar::replaceAll);
    connect(close, &QPushButton::clicked, this, &QWidget::hide);
    hide();
}

void FindBar::open()
{
    if (m_editor && m_editor->hasSelectedText() && !m_editor->selectedText().contains(u'\n'))
        m_find->setText(m_editor->selectedText());
    show();
    m_find->setFocus();
    m_find->selectAll();
}

void FindBar::setFindText(const QString &text)
{
    m_find->setText(text);
}

void FindBar::setOptions(bool caseSensitive, bool wholeWords, bool regularExpression)
{
    m_case->setChecked(caseSensitive);
    m_word->setChecked(wholeWords);
    m_regex->setChecked(regularExpression);
}

void FindBar::setReplaceText(const QString &text)
{
    m_replace->setText(text);
}

bool FindBar::find(bool forward, bool wrap)
{
    if (!m_editor || m_find->text().isEmpty()) return false;
    int line = -1, index = -1;
    if (!forward) { // search backwards from the start of the selection
        int l2 = 0, i2 = 0;
        m_editor->getSelection(&line, &index, &l2, &i2);
        if (line < 0) m_editor->getCursorPosition(&line, &index);
    }
    return m_editor->findFirst(m_find->text(), m_regex->isChecked(), m_case->isChecked(),
                               m_word->isChecked(), wrap, forward, line, index);
}

bool FindBar::findNext(bool forward)
{
    const bool found = find(forward, true);
    m_status->setText(found || m_find->text().isEmpty() ? QString() : tr("Not found"));
    return found;
}

bool FindBar::replaceOne()
{
    if (!m_editor) return false;
    // The selection is a match (from the last find): replace it, then find the next one.
    if (m_editor->hasSelectedText()) m_editor->replace(m_replace->text());
    return findNext(true);
}

int FindBar::replaceAll()
{
    if (!m_editor || m_find->text().isEmpty()) return 0;
    int n = 0;
    m_editor->beginUndoAction();
    m_editor->setCursorPosition(0, 0);
    // No wrap: each replacement moves on, so the loop ends at the document's end.
    while (m_editor->findFirst(m_find->text(), m_regex->isChecked(), m_case->isChecked(),
                               m_word->isChecked(), false, true, -1, -1, true) &&
           n < 1000000) {
        m_editor->replace(m_replace->text());
        ++n;
    }
    m_editor->endUndoAction();
    m_status->setText(tr("%n replaced", nullptr, n));
    return n;
}

void FindBar::keyPressEvent(QKeyEvent *e)
{
    if (e->key() == Qt::Key_Escape) {
        hide();
        if (m_editor) m_editor->setFocus();
        return;
    }
    QWidget::keyPressEvent(e);
}

} // namespace mpml3d::editor
