#include "scripteditor.h"

#include "documents/languageservice.h"
#include "documents/recovery.h"
#include "formats/readfile.h"
#include "mpml/parser.h"

#include <Qsci/qscicommand.h>
#include <Qsci/qscicommandset.h>
#include <Qsci/qscilexerxml.h>

#include <QFile>
#include <QFileInfo>
#include <QFontDatabase>
#include <QKeyEvent>
#include <QLabel>
#include <QSaveFile>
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

const LanguageService &languageService()
{
    static const LanguageService service;
    return service;
}

/// UTF-16 index of a UTF-8 byte offset of `text`.
qsizetype utf16Index(const QString &text, qsizetype byteOffset)
{
    qsizetype bytes = 0;
    for (qsizetype i = 0; i < text.size(); ++i) {
        if (bytes >= byteOffset) return i;
        const char16_t c = text[i].unicode();
        if (QChar::isHighSurrogate(c) && i + 1 < text.size()) {
            bytes += 4;
            ++i;
        } else {
            bytes += c < 0x80 ? 1 : c < 0x800 ? 2 : 3;
        }
    }
    return text.size();
}

constexpr char kBom[] = "\xef\xbb\xbf";
constexpr QChar kNulSymbol(0x2400); ///< SYMBOL FOR NULL
constexpr char kNulSymbolUtf8[] = "\xe2\x90\x80";

/// Why `bytes` (a file's content after `skipped` bytes of byte order mark) is not text
/// that the editor holds unchanged, or empty: the first NUL byte, or the first character
/// where decoding as UTF-8 and encoding again differ (a byte that starts no character, an
/// overlong, truncated or surrogate sequence), with where it is.
QString notTextReason(const QString &path, const QByteArray &bytes, const QString &decoded,
                      qsizetype skipped)
{
    const QByteArray again = decoded.toUtf8();
    qsizetype bad = 0;
    while (bad < bytes.size() && bad < again.size() && bytes[bad] == again[bad])
        ++bad;
    if (bad == bytes.size() && bad == again.size()) bad = -1;
    // The start of the character that differs (the bytes before it are the same).
    while (bad > 0 && bad < again.size() && (uchar(again[bad]) & 0xc0) == 0x80)
        --bad;
    const qsizetype nul = bytes.indexOf('\0');
    const bool isNul = nul >= 0 && (bad < 0 || nul <= bad);
    const qsizetype at = isNul ? nul : bad;
    if (at < 0) return {};
    const qsizetype line = bytes.left(at).count('\n') + 1;
    const qsizetype column = at - (at > 0 ? bytes.lastIndexOf('\n', at - 1) + 1 : 0) + 1;
    const QString where =
        QStringLiteral("byte %1 (line %2, column %3)").arg(at + skipped).arg(line).arg(column);
    const QString what =
        isNul ? QStringLiteral("%1 is not text: %2 is a NUL byte").arg(path, where)
              : QStringLiteral("%1 is not UTF-8 text: %2 starts an invalid UTF-8 sequence (%3)")
                    .arg(path, where, QString::fromLatin1(bytes.mid(at, 4).toHex(' ').toUpper()));
    return what +
           QStringLiteral(". It is open read-only: the text shown is not what the file "
                          "holds, and saving it would destroy the file.") +
           (isNul ? QString()
                  : QStringLiteral(" To edit it here, convert it to UTF-8 first (for a Latin-1 "
                                   "file: iconv -f LATIN1 -t UTF-8)."));
}

} // namespace

ScriptEditor::ScriptEditor(RecoveryStore *recovery, QWidget *parent)
    : QsciScintilla(parent), m_recovery(recovery), m_recoveryId(RecoveryStore::newId())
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

    m_autosave.setSingleShot(true); // 2 s unless the preferences say otherwise
    connect(&m_autosave, &QTimer::timeout, this, &ScriptEditor::autosaveNow);
    connect(this, &QsciScintilla::textChanged, this, &ScriptEditor::onTextChanged);
    connect(this, &QsciScintilla::modificationChanged, this, &ScriptEditor::titleChanged);
    connect(&m_validator, &LiveValidator::finished, this, &ScriptEditor::showValidation);
    connect(this, &QsciScintillaBase::SCN_DWELLSTART, this, [this](int position, int x, int y) {
        if (position < 0) return;
        const QString tip = hoverText(position);
        if (!tip.isEmpty()) QToolTip::showText(mapToGlobal(QPoint(x, y + 12)), tip, this);
    });
    connect(this, &QsciScintillaBase::SCN_DWELLEND, this, [] { QToolTip::hideText(); });
    connect(this, &QsciScintilla::userListActivated, this,
            [this](int, const QString &item) { insertCompletion(item); });
    connect(&m_watcher, &QFileSystemWatcher::fileChanged, this, [this](const QString &) {
        const QByteArray now = formats::readFileBounded(m_path, ParseLimits().maxBytes).bytes;
        watch(); // an atomic replace drops the watch
        if (QFileInfo::exists(m_path) && now != m_diskBytes) Q_EMIT changedOnDisk();
    });
}

ScriptEditor::~ScriptEditor() = default;

QByteArray ScriptEditor::currentBytes() const
{
    return m_bom ? QByteArray(kBom) + text().toUtf8() : text().toUtf8();
}

void ScriptEditor::setReadOnlyReason(const QString &reason)
{
    m_readOnlyReason = reason;
    setReadOnly(!reason.isEmpty());
    m_banner->setText(tr("Read-only. %1").arg(reason));
    m_banner->setVisible(!reason.isEmpty());
    placeBanner();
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

bool ScriptEditor::load(const QString &path, QString *error)
{
    formats::FileRead r = formats::readFileBounded(path, ParseLimits().maxBytes);
    if (!r.ok()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(
                path, r.status == formats::FileRead::Status::TooLarge
                          ? formats::tooLargeMessage(ParseLimits().maxBytes)
                          : r.error);
        return false;
    }
    m_diskBytes = std::move(r.bytes);
    m_path = QFileInfo(path).absoluteFilePath();
    m_bom = m_diskBytes.startsWith(kBom);
    const QByteArray body = m_bom ? m_diskBytes.mid(3) : m_diskBytes;
    const QString decoded = QString::fromUtf8(body);
    QString reason = notTextReason(m_path, body, decoded, m_bom ? 3 : 0);
    m_loading = true;
    setReadOnly(false); // Scintilla ignores even setText() while read-only
    // A NUL would end the text Scintilla is given: shown as the symbol for null instead.
    setText(reason.isEmpty() ? decoded : QString(decoded).replace(QChar(0), kNulSymbol));
    // ...drawn as Scintilla draws control characters, a "NUL" blob.
    if (reason.isEmpty())
        SendScintilla(SCI_CLEARREPRESENTATION, kNulSymbolUtf8, static_cast<const char *>(nullptr));
    else
        SendScintilla(SCI_SETREPRESENTATION, kNulSymbolUtf8, "NUL");
    m_loading = false;
    if (reason.isEmpty() && text().toUtf8() != body) // what the editor holds is the file
        reason = QStringLiteral("%1 cannot be shown unchanged. It is open read-only.").arg(m_path);
    setReadOnlyReason(reason);
    setModified(false);
    m_diverged = false;
    SendScintilla(SCI_EMPTYUNDOBUFFER);
    m_validator.setFileName(m_path);
    if (reason.isEmpty()) m_validator.checkNow(text());
    watch();
    Q_EMIT titleChanged();
    return true;
}

bool ScriptEditor::reload(QString *error)
{
    const int line = SendScintilla(SCI_LINEFROMPOSITION, SendScintilla(SCI_GETCURRENTPOS));
    if (!load(m_path, error)) return false;
    setCursorPosition(line, 0);
    m_recovery->remove(m_recoveryId);
    return true;
}

void ScriptEditor::restore(const QString &path, const QString &recovered)
{
    if (!path.isEmpty()) {
        QString ignored;
        if (!load(path, &ignored)) {
            m_path = path; // the file is gone: saving writes it anew
            m_diskBytes.clear();
        } else if (!m_readOnlyReason.isEmpty()) {
            m_path.clear(); // the file is no text now: Save asks where the text goes
            m_diskBytes.clear();
            m_bom = false;
            watch();
        }
    }
    setReadOnlyReason({});
    setText(recovered);
    m_diverged = true; // unsaved, even where the recovered text equals the file
    m_validator.setFileName(m_path);
    m_validator.checkNow(text());
    autosaveNow();
    Q_EMIT titleChanged();
}

bool ScriptEditor::writeFile(const QString &path, QString *error)
{
    const QByteArray bytes = currentBytes();
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
        if (error) *error = QStringLiteral("cannot save %1: %2").arg(path, f.errorString());
        return false; // QSaveFile left the old file as it was
    }
    m_diskBytes = bytes;
    return true;
}

bool ScriptEditor::save(QString *error)
{
    if (m_path.isEmpty()) {
        if (error) *error = QStringLiteral("the document has no file yet: use Save As");
        return false;
    }
    return saveAs(m_path, error);
}

bool ScriptEditor::saveAs(const QString &path, QString *error)
{
    if (!m_readOnlyReason.isEmpty()) {
        if (error) *error = QStringLiteral("not saved: %1").arg(m_readOnlyReason);
        return false;
    }
    const QString absolute = QFileInfo(path).absoluteFilePath();
    if (!writeFile(absolute, error)) return false;
    const bool renamed = absolute != m_path;
    m_path = absolute;
    setModified(false);
    m_diverged = false;
    m_recovery->remove(m_recoveryId);
    watch();
    if (renamed) {
        m_validator.setFileName(m_path);
        m_validator.checkNow(text());
    }
    Q_EMIT titleChanged();
    return true;
}

void ScriptEditor::watch()
{
    if (!m_watcher.files().isEmpty()) m_watcher.removePaths(m_watcher.files());
    if (!m_path.isEmpty() && QFileInfo::exists(m_path)) m_watcher.addPath(m_path);
}

QString ScriptEditor::displayName() const
{
    return m_path.isEmpty() ? QStringLiteral("untitled.mpml3d") : QFileInfo(m_path).fileName();
}

void ScriptEditor::fitLineNumbers()
{
    const int digits = std::max(4, int(QString::number(std::max(1, lines())).size())) + 1;
    if (digits == m_marginDigits) return;
    m_marginDigits = digits;
    setMarginWidth(0, QString(digits, u'0'));
}

QString ScriptEditor::title() const
{
    const QString name =
        m_path.isEmpty() ? QStringLiteral("untitled.mpml3d") : QFileInfo(m_path).fileName();
    return hasUnsavedChanges() ? name + u'*' : name;
}

void ScriptEditor::markUnsaved()
{
    if (!m_readOnlyReason.isEmpty()) return; // nothing here is the user's
    m_diverged = true;
    autosaveNow();
    Q_EMIT titleChanged();
}

bool ScriptEditor::isCatalog() const
{
    return rootElementName(text()) == u"Gestures";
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
    m_validator.setDelay(std::clamp(validationDelayMs, 0, 5000));
    m_autosaveDelay = std::clamp(autosaveDelayMs, 500, 15000);
    if (m_autosave.isActive() && m_autosave.remainingTime() > m_autosaveDelay)
        m_autosave.start(m_autosaveDelay); // a shorter delay counts from now
}

void ScriptEditor::onTextChanged()
{
    if (m_loading) return;
    m_validator.schedule(text());
    // The deadline runs from the first unsaved edit: typing on does not put it off.
    if (hasUnsavedChanges() && !m_autosave.isActive()) m_autosave.start(m_autosaveDelay);
}

void ScriptEditor::autosaveNow()
{
    m_autosave.stop();
    if (!m_readOnlyReason.isEmpty()) return;
    if (!hasUnsavedChanges()) {
        m_recovery->remove(m_recoveryId); // undone back to the file: nothing to recover
        return;
    }
    QString error;
    if (!m_recovery->write(m_recoveryId, m_path, text(), &error))
        qWarning("autosave failed: %s", qPrintable(error));
}

void ScriptEditor::discardRecovery()
{
    m_autosave.stop();
    m_recovery->remove(m_recoveryId);
}

bool ScriptEditor::validationCurrent() const
{
    return m_validation && m_validation->generation == m_validator.generation() &&
           !m_validator.busy();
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

void ScriptEditor::setRuntimeDiagnostics(const QList<QPair<int, QString>> &lineMessages)
{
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

bool ScriptEditor::applyFix(const Fix &fix)
{
    if (!m_validation || !validationCurrent()) return false; // offsets of another text
    QList<TextEdit> edits = fix.edits;
    std::sort(edits.begin(), edits.end(), [](const TextEdit &a, const TextEdit &b) {
        return a.range.start.offset > b.range.start.offset; // back to front
    });
    beginUndoAction();
    for (const TextEdit &e : edits) {
        SendScintilla(SCI_SETTARGETRANGE, e.range.start.offset, e.range.end.offset);
        const QByteArray bytes = e.newText.toUtf8();
        SendScintilla(SCI_REPLACETARGET, bytes.size(), bytes.constData());
    }
    endUndoAction();
    return true;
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
    const QString docs = languageService().docsAt(
        t, utf16Index(t, byteOffset), m_validation ? m_validation->result.document : nullptr);
    if (!docs.isEmpty()) parts << docs;
    return parts.join(QStringLiteral("\n\n"));
}

void ScriptEditor::complete()
{
    const QString t = text();
    const qsizetype cursor = utf16Index(t, SendScintilla(SCI_GETCURRENTPOS));
    const Completion c = languageService().complete(
        t, cursor, m_validation ? m_validation->result.document : nullptr);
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
    SendScintilla(SCI_SETTARGETRANGE, begin, cursor);
    const QByteArray bytes = insert.toUtf8();
    SendScintilla(SCI_REPLACETARGET, bytes.size(), bytes.constData());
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
    QsciScintilla::keyPressEvent(e);
    const QString typed = e->text();
    if (typed == u"<" || typed == u"." || typed == u"(" || typed == u"\"" || typed == u",")
        complete();
}

} // namespace mpml3d::editor
