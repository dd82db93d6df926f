#include "scripteditor.h"

#include "documents/languageservice.h"
#include "documents/recovery.h"

#include <Qsci/qscicommand.h>
#include <Qsci/qscicommandset.h>
#include <Qsci/qscilexerxml.h>

#include <QFontDatabase>
#include <QKeyEvent>
#include <QLabel>
#include <QToolTip>

namespace mpml3d::editor {

namespace {

// Indicators (Scintilla numbers them 0..35; the lexer uses none of these).
constexpr int kErrorIndicator = 8, kWarningIndicator = 9, kNoteIndicator = 10;
constexpr int kTokenIndicator = 12; // + TokenKind: Entity .. Reference
constexpr int kReferenceIndicator = 20;
// Markers in the symbol margin.
constexpr int kErrorMarker = 1, kWarningMarker = 2, kRuntimeMarker = 3;

QColor tokenColor(TokenKind k)
{
    switch (k) {
    case TokenKind::Entity:
        return QColor(0x00, 0x6d, 0x8f);
    case TokenKind::Command:
        return QColor(0x7a, 0x2e, 0xb8);
    case TokenKind::String:
        return QColor(0xa3, 0x4a, 0x00);
    case TokenKind::Number:
        return QColor(0x1a, 0x7f, 0x37);
    case TokenKind::Keyword:
        return QColor(0x00, 0x45, 0xb5);
    case TokenKind::Reference:
        return QColor(0x8f, 0x00, 0x5e);
    }
    return Qt::black;
}

constexpr char kNulSymbolUtf8[] = "\xe2\x90\x80";

} // namespace

ScriptEditor::ScriptEditor(studio::ScriptDocument *document, QWidget *parent)
    : QsciScintilla(parent), m_document(document)
{
    setUp();
}

ScriptEditor::ScriptEditor(RecoveryStore *recovery, QWidget *parent)
    : QsciScintilla(parent), m_document(new studio::ScriptDocument(recovery, this))
{
    setUp();
}

ScriptEditor::~ScriptEditor() = default;

void ScriptEditor::setUp()
{
    setUtf8(true);
    m_lexer = new QsciLexerXML(this);
    const QFont mono = QFontDatabase::systemFont(QFontDatabase::FixedFont);
    m_lexer->setDefaultFont(mono);
    m_lexer->setFont(mono);
    m_lexer->setFoldCompact(false);
    setLexer(m_lexer);
    setFolding(QsciScintilla::BoxedTreeFoldStyle, 2);
    setMarginType(0, QsciScintilla::NumberMargin);
    fitLineNumbers();
    connect(this, &QsciScintilla::linesChanged, this, &ScriptEditor::fitLineNumbers);
    setMarginType(1, QsciScintilla::SymbolMargin);
    setMarginWidth(1, 16);
    setMarginMarkerMask(1, (1 << kErrorMarker) | (1 << kWarningMarker) | (1 << kRuntimeMarker));
    markerDefine(QsciScintilla::Circle, kErrorMarker);
    setMarkerBackgroundColor(QColor(0xd3, 0x2f, 0x2f), kErrorMarker);
    setMarkerForegroundColor(QColor(0x8b, 0x00, 0x00), kErrorMarker);
    markerDefine(QsciScintilla::Circle, kWarningMarker);
    setMarkerBackgroundColor(QColor(0xf0, 0xa0, 0x00), kWarningMarker);
    setMarkerForegroundColor(QColor(0x99, 0x66, 0x00), kWarningMarker);
    markerDefine(QsciScintilla::RightTriangle, kRuntimeMarker);
    setMarkerBackgroundColor(QColor(0xc0, 0x30, 0xc0), kRuntimeMarker);
    indicatorDefine(QsciScintilla::SquiggleLowIndicator, kErrorIndicator);
    setIndicatorForegroundColor(QColor(0xe0, 0x20, 0x20), kErrorIndicator);
    indicatorDefine(QsciScintilla::SquiggleLowIndicator, kWarningIndicator);
    setIndicatorForegroundColor(QColor(0xd0, 0x90, 0x00), kWarningIndicator);
    indicatorDefine(QsciScintilla::DotsIndicator, kNoteIndicator);
    setIndicatorForegroundColor(QColor(0x60, 0x60, 0x60), kNoteIndicator);
    for (int k = 0; k <= int(TokenKind::Reference); ++k) {
        indicatorDefine(QsciScintilla::TextColorIndicator, kTokenIndicator + k);
        setIndicatorForegroundColor(tokenColor(TokenKind(k)), kTokenIndicator + k);
    }
    indicatorDefine(QsciScintilla::StraightBoxIndicator, kReferenceIndicator);
    setIndicatorForegroundColor(QColor(0x3d, 0x8b, 0xff, 90), kReferenceIndicator);
    setAnnotationDisplay(QsciScintilla::AnnotationBoxed);
    setAutoIndent(true);
    setIndentationsUseTabs(false);
    setIndentationWidth(2);
    setTabWidth(2);
    setBraceMatching(QsciScintilla::SloppyBraceMatch);
    setCaretLineVisible(true);
    setCaretLineBackgroundColor(QColor(0xf4, 0xf6, 0xfa));
    setWrapMode(QsciScintilla::WrapNone);
    SendScintilla(SCI_SETMOUSEDWELLTIME, 500);

    m_banner = new QLabel(this);
    m_banner->setObjectName(QStringLiteral("readOnlyBanner"));
    m_banner->setWordWrap(true);
    m_banner->setTextFormat(Qt::PlainText);
    m_banner->setStyleSheet(QStringLiteral("QLabel { background: #fff3cd; color: #4d3800; "
                                           "border-bottom: 1px solid #d9b64a; padding: 6px; }"));
    m_banner->hide();

    connect(this, &QsciScintillaBase::SCN_DWELLSTART, this, [this](int position, int x, int y) {
        if (position < 0) return;
        const QString tip = hoverText(position);
        if (!tip.isEmpty()) QToolTip::showText(mapToGlobal(QPoint(x, y + 12)), tip, this);
    });
    connect(this, &QsciScintillaBase::SCN_DWELLEND, this, [] { QToolTip::hideText(); });
    connect(this, &QsciScintilla::userListActivated, this,
            [this](int, const QString &item) { insertCompletion(item); });

    // The document keeps the one undo history: Scintilla collects none, and its undo keys
    // are the document's (the window's Edit > Undo, or keyPressEvent() without a window).
    SendScintilla(SCI_SETUNDOCOLLECTION, false);
    SendScintilla(SCI_EMPTYUNDOBUFFER);
    SendScintilla(SCI_ALLOCATELINECHARACTERINDEX, SC_LINECHARACTERINDEX_UTF16);
    for (QsciCommand *c : standardCommands()->commands())
        if (c->command() == QsciCommand::Undo || c->command() == QsciCommand::Redo) {
            c->setKey(0);
            c->setAlternateKey(0);
        }
    connect(this, &QsciScintillaBase::SCN_MODIFIED, this,
            [this](int position, int type, const char *text, int length, int, int, int, int, int,
                   int) { onScintillaModified(position, type, text, length); });
    connect(m_document, &studio::TextDocument::contentsChanged, this, &ScriptEditor::mirror);
    connect(m_document, &studio::TextDocument::reset, this, &ScriptEditor::mirrorReset);
    connect(m_document, &studio::Document::readOnlyChanged, this, &ScriptEditor::showReadOnly);
    connect(m_document, &studio::Document::titleChanged, this, &ScriptEditor::titleChanged);
    connect(m_document, &studio::Document::changedOnDisk, this, &ScriptEditor::changedOnDisk);
    connect(m_document, &studio::Document::checked, this, &ScriptEditor::showValidation);
    connect(m_document, &studio::ScriptDocument::runtimeDiagnosticsChanged, this,
            &ScriptEditor::showRuntimeDiagnostics);
    if (!m_document->text().isEmpty() || m_document->isReadOnly()) mirrorReset();
    if (m_document->validation()) showValidation(m_document->validation());
    showRuntimeDiagnostics();
}

void ScriptEditor::showReadOnly()
{
    const QString &reason = m_document->readOnlyReason();
    setReadOnly(!reason.isEmpty());
    // A NUL of the file is shown as the symbol for null, drawn as Scintilla draws control
    // characters: a "NUL" blob.
    if (reason.isEmpty())
        SendScintilla(SCI_CLEARREPRESENTATION, kNulSymbolUtf8, static_cast<const char *>(nullptr));
    else
        SendScintilla(SCI_SETREPRESENTATION, kNulSymbolUtf8, "NUL");
    m_banner->setText(tr("Read-only. %1").arg(reason));
    m_banner->setVisible(!reason.isEmpty());
    placeBanner();
}

void ScriptEditor::onScintillaModified(int position, int type, const char *text, int length)
{
    if (m_mirroring) return;
    Edit edit;
    if (type & SC_MOD_INSERTTEXT) {
        edit.position = SendScintilla(SCI_COUNTCODEUNITS, 0, position);
        edit.inserted = QString::fromUtf8(text, length);
    } else if (type & SC_MOD_BEFOREDELETE) {
        edit.position = SendScintilla(SCI_COUNTCODEUNITS, 0, position);
        edit.removed = SendScintilla(SCI_COUNTCODEUNITS, position, position + length);
    } else {
        return;
    }
    m_edits << edit;
    if (m_editDepth == 0) pushEdits();
}

void ScriptEditor::pushEdits()
{
    if (m_edits.isEmpty()) return;
    const QList<Edit> edits = std::exchange(m_edits, {});
    m_applying = true;
    // A removal and an insertion at the same place (typing over a selection, a replacement)
    // are one replacement.
    if (edits.size() == 1 || (edits.size() == 2 && edits[0].inserted.isEmpty() &&
                              edits[1].removed == 0 && edits[0].position == edits[1].position)) {
        m_document->replace(edits[0].position, edits[0].removed, edits.back().inserted);
    } else {
        m_document->undoStack()->beginMacro(tr("Edit"));
        for (const Edit &e : edits)
            m_document->replace(e.position, e.removed, e.inserted);
        m_document->undoStack()->endMacro();
    }
    m_applying = false;
}

void ScriptEditor::beginUndoAction()
{
    ++m_editDepth;
}

void ScriptEditor::endUndoAction()
{
    if (m_editDepth > 0 && --m_editDepth == 0) pushEdits();
}

void ScriptEditor::undo()
{
    m_document->undoStack()->undo();
}

void ScriptEditor::redo()
{
    m_document->undoStack()->redo();
}

void ScriptEditor::setText(const QString &text)
{
    beginUndoAction();
    QsciScintilla::setText(text);
    endUndoAction();
}

void ScriptEditor::paste()
{
    beginUndoAction();
    QsciScintilla::paste();
    endUndoAction();
}

void ScriptEditor::cut()
{
    beginUndoAction();
    QsciScintilla::cut();
    endUndoAction();
}

void ScriptEditor::replace(const QString &replaceStr)
{
    beginUndoAction();
    QsciScintilla::replace(replaceStr);
    endUndoAction();
}

void ScriptEditor::replaceSelectedText(const QString &text)
{
    beginUndoAction();
    QsciScintilla::replaceSelectedText(text);
    endUndoAction();
}

void ScriptEditor::inputMethodEvent(QInputMethodEvent *e)
{
    beginUndoAction();
    QsciScintilla::inputMethodEvent(e);
    endUndoAction();
}

void ScriptEditor::dropEvent(QDropEvent *e)
{
    beginUndoAction();
    QsciScintilla::dropEvent(e);
    endUndoAction();
}

void ScriptEditor::mirror(qsizetype position, qsizetype removed, qsizetype added)
{
    if (m_applying) return;
    const long begin = SendScintilla(SCI_POSITIONRELATIVECODEUNITS, 0L, long(position));
    const long end = SendScintilla(SCI_POSITIONRELATIVECODEUNITS, begin, long(removed));
    const QByteArray bytes = m_document->text().mid(position, added).toUtf8();
    m_mirroring = true;
    const bool readOnly = isReadOnly();
    setReadOnly(false); // Scintilla ignores every change while read-only
    SendScintilla(SCI_SETTARGETRANGE, begin, end);
    SendScintilla(SCI_REPLACETARGET, bytes.size(), bytes.constData());
    setReadOnly(readOnly);
    m_mirroring = false;
    // The caret after the change, as an undo in the widget would put it.
    SendScintilla(SCI_GOTOPOS, static_cast<unsigned long>(begin + bytes.size()));
}

void ScriptEditor::mirrorReset()
{
    // The line the caret was on stays (a reload shows the same place).
    const int line = int(SendScintilla(SCI_LINEFROMPOSITION, SendScintilla(SCI_GETCURRENTPOS)));
    m_mirroring = true;
    setReadOnly(false);
    QsciScintilla::setText(m_document->text());
    m_mirroring = false;
    m_edits.clear();
    showReadOnly();
    setCursorPosition(std::min(line, std::max(lines() - 1, 0)), 0);
}

void ScriptEditor::placeBanner()
{
    if (m_banner->isHidden()) {
        setViewportMargins(0, 0, 0, 0);
        return;
    }
    const QRect r = contentsRect();
    const int h = m_banner->heightForWidth(r.width());
    m_banner->setGeometry(r.x(), r.y(), r.width(), h);
    setViewportMargins(0, h, 0, 0);
}

void ScriptEditor::resizeEvent(QResizeEvent *e)
{
    QsciScintilla::resizeEvent(e);
    placeBanner();
}

void ScriptEditor::fitLineNumbers()
{
    const int digits = std::max(4, int(QString::number(std::max(1, lines())).size())) + 1;
    if (digits == m_marginDigits) return;
    m_marginDigits = digits;
    setMarginWidth(0, QString(digits, u'0'));
}

void ScriptEditor::setPreferences(int pointSize, int validationDelayMs, int autosaveDelayMs)
{
    QFont f = m_lexer->font(0);
    f.setPointSize(std::clamp(pointSize, 6, 48));
    m_lexer->setDefaultFont(f);
    m_lexer->setFont(f);
    setMarginsFont(f);
    m_marginDigits = 0; // the digits' width changed with the font
    fitLineNumbers();
    m_document->setValidationDelay(validationDelayMs);
    m_document->setAutosaveDelay(autosaveDelayMs);
}

void ScriptEditor::showValidation(const std::shared_ptr<const Validation> &v)
{
    m_validation = v;
    const int length = int(SendScintilla(SCI_GETLENGTH));
    for (int ind = kErrorIndicator; ind <= kTokenIndicator + int(TokenKind::Reference); ++ind) {
        SendScintilla(SCI_SETINDICATORCURRENT, ind);
        SendScintilla(SCI_INDICATORCLEARRANGE, 0, length);
    }
    markerDeleteAll(kErrorMarker);
    markerDeleteAll(kWarningMarker);
    for (const Token &t : v->tokens) {
        SendScintilla(SCI_SETINDICATORCURRENT, kTokenIndicator + int(t.kind));
        SendScintilla(SCI_INDICATORFILLRANGE, t.begin, t.end - t.begin);
    }
    for (const Diagnostic &d : v->result.diagnostics) {
        const int indicator = d.severity == Severity::Error     ? kErrorIndicator
                              : d.severity == Severity::Warning ? kWarningIndicator
                                                                : kNoteIndicator;
        qsizetype begin = d.range.start.offset, end = d.range.end.offset;
        if (begin < 0) continue;
        if (end <= begin) end = begin + 1; // an empty range still shows a mark
        SendScintilla(SCI_SETINDICATORCURRENT, indicator);
        SendScintilla(SCI_INDICATORFILLRANGE, begin, std::min<qsizetype>(end, length) - begin);
        if (d.severity != Severity::Note)
            markerAdd(d.range.start.line - 1,
                      d.severity == Severity::Error ? kErrorMarker : kWarningMarker);
    }
    Q_EMIT validated(v);
}

void ScriptEditor::showRuntimeDiagnostics()
{
    const QList<QPair<int, QString>> &lineMessages = m_document->runtimeDiagnostics();
    markerDeleteAll(kRuntimeMarker);
    clearAnnotations();
    QMap<int, QStringList> byLine;
    for (const auto &[line, message] : lineMessages)
        if (line > 0) byLine[line - 1] << message;
    for (auto it = byLine.cbegin(); it != byLine.cend(); ++it) {
        markerAdd(it.key(), kRuntimeMarker);
        annotate(it.key(), QStringLiteral("while playing: ") + it.value().join(u'\n'), 0);
    }
}

void ScriptEditor::goToOffset(qsizetype byteOffset)
{
    SendScintilla(SCI_GOTOPOS, static_cast<unsigned long>(byteOffset));
    SendScintilla(SCI_SCROLLCARET);
    setFocus();
}

QString ScriptEditor::hoverText(qsizetype byteOffset) const
{
    QStringList parts;
    if (m_validation)
        for (const Diagnostic &d : m_validation->result.diagnostics) {
            const qsizetype b = d.range.start.offset, e = std::max(d.range.end.offset, b + 1);
            if (byteOffset >= b && byteOffset < e)
                parts << QStringLiteral("%1: %2 [%3]")
                             .arg(severityName(d.severity), d.message, d.code);
        }
    const QString t = text();
    const QString docs = language().docsAt(t, utf16Index(t, byteOffset),
                                           m_validation ? m_validation->result.document : nullptr);
    if (!docs.isEmpty()) parts << docs;
    return parts.join(QStringLiteral("\n\n"));
}

const LanguageService &ScriptEditor::language() const
{
    // Completion reads gesture catalogs from the cache the document is checked with (the
    // workspace's), so that a saved catalog is offered at once.
    const auto &cache = m_document->validator().resourceCache();
    if (!m_language || m_languageCache != cache) {
        m_languageCache = cache;
        m_language = std::make_unique<LanguageService>(nullptr, cache.get());
    }
    return *m_language;
}

void ScriptEditor::complete()
{
    const QString t = text();
    const qsizetype cursor = utf16Index(t, SendScintilla(SCI_GETCURRENTPOS));
    const Completion c =
        language().complete(t, cursor, m_validation ? m_validation->result.document : nullptr);
    if (c.empty()) return;
    m_completionBegin = c.begin;
    m_completionInserts.clear();
    m_completionLabels.clear();
    m_completionDetails.clear();
    for (const CompletionItem &i : c.items) {
        m_completionLabels << i.label;
        m_completionInserts << i.insert;
        m_completionDetails << i.detail;
    }
    // Scintilla filters the list by what is typed after the prefix's start.
    SendScintilla(SCI_AUTOCSETSEPARATOR, '\n');
    SendScintilla(SCI_AUTOCSETIGNORECASE, true);
    SendScintilla(SCI_AUTOCSETAUTOHIDE, true);
    showUserList(1, m_completionLabels);
}

void ScriptEditor::insertCompletion(const QString &item)
{
    if (m_completionBegin < 0) return;
    const qsizetype k = m_completionLabels.indexOf(item);
    const QString insert = k >= 0 ? m_completionInserts[k] : item;
    // Replace from the prefix's start (a byte offset) to the cursor.
    const qsizetype begin = text().left(m_completionBegin).toUtf8().size();
    const qsizetype cursor = SendScintilla(SCI_GETCURRENTPOS);
    beginUndoAction();
    SendScintilla(SCI_SETTARGETRANGE, begin, cursor);
    const QByteArray bytes = insert.toUtf8();
    SendScintilla(SCI_REPLACETARGET, bytes.size(), bytes.constData());
    endUndoAction();
    SendScintilla(SCI_GOTOPOS, static_cast<unsigned long>(begin + bytes.size()));
    m_completionBegin = -1;
    // What was chosen, in a tip: a command's signature, an adverb's range, a word.
    if (k >= 0 && !m_completionDetails[k].isEmpty()) {
        const QByteArray tip = m_completionDetails[k].toUtf8();
        SendScintilla(SCI_CALLTIPSHOW, static_cast<unsigned long>(begin + bytes.size()),
                      tip.constData());
    }
}

bool ScriptEditor::goToDefinition()
{
    if (!m_validation) return false;
    const qsizetype cursor = utf16Index(text(), SendScintilla(SCI_GETCURRENTPOS));
    const Occurrence *o = occurrenceAt(m_validation->names, cursor);
    if (!o) return false;
    for (const Occurrence &d : m_validation->names)
        if (d.definition && d.key == o->key) {
            goToOffset(m_validation->byteOffset(d.begin));
            return true;
        }
    return false;
}

QList<Occurrence> ScriptEditor::findReferences()
{
    QList<Occurrence> found;
    SendScintilla(SCI_SETINDICATORCURRENT, kReferenceIndicator);
    SendScintilla(SCI_INDICATORCLEARRANGE, 0, SendScintilla(SCI_GETLENGTH));
    if (!m_validation) return found;
    const qsizetype cursor = utf16Index(text(), SendScintilla(SCI_GETCURRENTPOS));
    const Occurrence *o = occurrenceAt(m_validation->names, cursor);
    if (!o) return found;
    for (const Occurrence &x : m_validation->names)
        if (x.key == o->key) {
            found << x;
            const qsizetype b = m_validation->byteOffset(x.begin),
                            e = m_validation->byteOffset(x.end);
            SendScintilla(SCI_INDICATORFILLRANGE, b, e - b);
        }
    Q_EMIT referencesFound(found);
    return found;
}

void ScriptEditor::releaseKeys(const QList<QKeySequence> &keys)
{
    // What the editor does for these itself is what the window's actions ask of it.
    static const QList<QsciCommand::Command> same = {
        QsciCommand::Undo,          QsciCommand::Redo,  QsciCommand::SelectionCut,
        QsciCommand::SelectionCopy, QsciCommand::Paste, QsciCommand::SelectAll};
    for (QsciCommand *c : standardCommands()->commands()) {
        if (same.contains(c->command())) continue;
        for (const QKeySequence &k : keys) {
            if (k.isEmpty()) continue;
            const int key = k[0].toCombined();
            if (c->key() == key) c->setKey(0);
            if (c->alternateKey() == key) c->setAlternateKey(0);
        }
    }
}

void ScriptEditor::keyPressEvent(QKeyEvent *e)
{
    if (e->key() == Qt::Key_F12) {
        if (e->modifiers() & Qt::ShiftModifier)
            findReferences();
        else
            goToDefinition();
        return;
    }
    if (e->key() == Qt::Key_Space && e->modifiers() & Qt::ControlModifier) {
        complete();
        return;
    }
    if (e->matches(QKeySequence::Undo)) { // no window shortcut took it
        undo();
        return;
    }
    if (e->matches(QKeySequence::Redo)) {
        redo();
        return;
    }
    // Ctrl, Alt or Meta with a key the key map does not bind edits nothing: it goes on to
    // the window (Ctrl+Alt stays text: it is AltGr on some systems).
    const Qt::KeyboardModifiers mods = e->modifiers() & ~Qt::KeypadModifier;
    const bool command =
        (mods & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) &&
        (mods & (Qt::ControlModifier | Qt::AltModifier)) != (Qt::ControlModifier | Qt::AltModifier);
    if (command && !e->text().isEmpty() && !standardCommands()->boundTo(e->key() | int(mods))) {
        e->ignore();
        return;
    }
    beginUndoAction(); // what one key does is one step (typing merges into words)
    QsciScintilla::keyPressEvent(e);
    endUndoAction();
    const QString typed = e->text();
    if (typed == u"<" || typed == u"." || typed == u"(" || typed == u"\"" || typed == u",")
        complete();
}

} // namespace mpml3d::editor
