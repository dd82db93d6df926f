#include "catalogdocument_p.h"

#include "catalogcommands.h"
#include "document.h"
#include "xmlspans.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::studio {

namespace {

QString str(const std::string &s)
{
    return QString::fromStdString(s);
}

QString joinNumbers(const std::vector<float> &values)
{
    QStringList parts;
    for (float v : values)
        parts << formatNumber(v);
    return parts.join(u' ');
}

bool samePhases(const std::vector<anim::Phase> &a, const std::vector<anim::Phase> &b)
{
    return std::equal(
        a.begin(), a.end(), b.begin(), b.end(), [](const anim::Phase &x, const anim::Phase &y) {
            return x.name == y.name && x.begin == y.begin && x.end == y.end &&
                   x.performing == y.performing && x.vital == y.vital && x.vitalHold == y.vitalHold;
        });
}

bool sameAdverb(const anim::AdverbDimension &a, const anim::AdverbDimension &b)
{
    return a.name == b.name && a.min == b.min && a.max == b.max && a.defaultValue == b.defaultValue;
}

/// The edit that gives `element` the attribute `name` with `value`: the value replaced when
/// the attribute is there (nothing when it already reads so), else the attribute added after
/// the last one.
TextEdit attributeEdit(TextDocument *text, const XmlElementSpan &element, const QString &name,
                       const QString &value)
{
    if (const XmlAttributeSpan *a = element.attribute(name)) {
        const QString raw = text->text().mid(a->valueBegin, a->valueEnd - a->valueBegin);
        const QString escaped = escapeAttribute(value, a->quote);
        if (raw == escaped) return {text, a->valueBegin, raw, raw};
        return {text, a->valueBegin, raw, escaped};
    }
    return {text, element.attributesEnd, QString(),
            QStringLiteral(" %1=\"%2\"").arg(name, escapeAttribute(value))};
}

TextEdit removeAttributeEdit(TextDocument *text, const XmlElementSpan &element, const QString &name)
{
    const XmlAttributeSpan *a = element.attribute(name);
    if (!a) return {text, 0, QString(), QString()};
    return {text, a->begin, text->text().mid(a->begin, a->end - a->begin), QString()};
}

bool changes(const TextEdit &e)
{
    return e.removed != e.inserted;
}

/// Whether `command` or one of its children (a macro's) is a command of `document`.
bool isCommandOf(const QUndoCommand *command, const CatalogDocument *document)
{
    if (const auto *c = dynamic_cast<const CatalogCommand *>(command);
        c && c->document() == document)
        return true;
    for (int i = 0; i < command->childCount(); ++i)
        if (isCommandOf(command->child(i), document)) return true;
    return false;
}

/// Whether `command` or one of its children edits `text`.
bool editsText(const QUndoCommand *command, const TextDocument *text)
{
    if (const auto *c = dynamic_cast<const CatalogCommand *>(command); c && c->touches(text))
        return true;
    for (int i = 0; i < command->childCount(); ++i)
        if (editsText(command->child(i), text)) return true;
    return false;
}

} // namespace

struct CatalogDocument::Spans
{
    XmlSpans xml;
    int root = 0;
    struct Gesture
    {
        int element = -1;
        std::vector<int> adverbs, samples;
    };
    std::vector<Gesture> gestures;
};

CatalogDocument::CatalogDocument(QObject *parent)
    : QObject(parent), m_ownText(std::make_unique<TextDocument>()), m_text(m_ownText.get())
{
    attach();
}

CatalogDocument::CatalogDocument(TextDocument *text, QObject *parent)
    : QObject(parent), m_text(text)
{
    attach();
}

void CatalogDocument::attach()
{
    if (Document *d = document()) {
        m_fileName = d->path();
        connect(d, &Document::pathChanged, this, [this] {
            setFileName(document()->path());
            rebaseAnimationFiles();
        });
        d->setCompanion(this);
        connect(this, &CatalogDocument::animationTextChanged, d, &Document::companionEdited);
        connect(this, &CatalogDocument::catalogChanged, this, &CatalogDocument::loadAnimationFiles);
        connect(&m_animationWatcher, &QFileSystemWatcher::fileChanged, this,
                &CatalogDocument::animationFileChanged);
    }
    connect(m_text, &TextDocument::contentsChanged, this, &CatalogDocument::textChanged);
    connect(m_text, &TextDocument::reset, this, &CatalogDocument::textChanged);
    reread();
    loadAnimationFiles();
}

CatalogDocument::~CatalogDocument()
{
    if (m_ownText) return;
    if (Document *d = document(); d && d->companion() == this) d->setCompanion(nullptr);
    m_text->disconnect(this);
    // The text lives on: no command of this document may be left on its stack to be undone.
    QUndoStack *stack = m_text->undoStack();
    for (int i = 0; i < stack->count(); ++i)
        if (isCommandOf(stack->command(i), this)) {
            stack->clear();
            break;
        }
}

TextDocument *CatalogDocument::textDocument()
{
    return m_text;
}
const TextDocument *CatalogDocument::textDocument() const
{
    return m_text;
}
Document *CatalogDocument::document() const
{
    return qobject_cast<Document *>(m_text);
}
QUndoStack *CatalogDocument::undoStack()
{
    return m_text->undoStack();
}
const QString &CatalogDocument::text() const
{
    return m_text->text();
}
QString CatalogDocument::fileName() const
{
    return m_fileName;
}
const anim::GestureCatalog &CatalogDocument::catalog() const
{
    return m_catalog;
}
bool CatalogDocument::isValid() const
{
    return m_spans != nullptr;
}
const formats::FormatError &CatalogDocument::error() const
{
    return m_error;
}
const QString &CatalogDocument::refusal() const
{
    return m_refusal;
}

void CatalogDocument::load(const QString &text, const QString &fileName)
{
    m_fileName = fileName;
    m_text->resetText(text);
}

void CatalogDocument::setFileName(const QString &fileName)
{
    if (fileName == m_fileName) return;
    m_fileName = fileName;
    reread();
}

void CatalogDocument::textChanged()
{
    if (!m_applying) reread();
}

void CatalogDocument::reread()
{
    const bool wasValid = isValid();
    const formats::FormatError oldError = m_error;
    anim::GestureCatalog parsed;
    formats::FormatErrors errors;
    auto spans = std::make_unique<Spans>();
    bool ok = formats::parseCatalog(m_text->text().toUtf8(), m_fileName, parsed, errors);
    if (ok && !scanXml(m_text->text(), spans->xml)) {
        ok = false; // cannot happen for a text the reader accepted; never edit blindly
        errors.append({m_fileName, 0, 0, tr("the text could not be scanned for editing")});
    }
    if (!ok) {
        m_spans.reset();
        m_error = errors.isEmpty() ? formats::FormatError{m_fileName, 0, 0, tr("unreadable")}
                                   : errors.constLast();
        if (wasValid || oldError.message != m_error.message || oldError.line != m_error.line ||
            oldError.column != m_error.column)
            Q_EMIT validityChanged(false);
        return;
    }
    for (int g : spans->xml.children(spans->root, u"Gesture"))
        spans->gestures.push_back(
            {g, spans->xml.children(g, u"Adverb"), spans->xml.children(g, u"Sample")});
    m_spans = std::move(spans);
    m_error = {};

    anim::GestureCatalog old = std::move(m_catalog);
    m_catalog = std::move(parsed);
    bool same = old.model == m_catalog.model && old.secondary == m_catalog.secondary &&
                old.gestures.size() == m_catalog.gestures.size();
    for (size_t g = 0; same && g < old.gestures.size(); ++g)
        same = old.gestures[g].samples.size() == m_catalog.gestures[g].samples.size() &&
               old.gestures[g].adverbs.size() == m_catalog.gestures[g].adverbs.size();
    bool changed = !same;
    if (!same) {
        Q_EMIT structureChanged();
    } else {
        for (size_t g = 0; g < old.gestures.size(); ++g) {
            const anim::GestureDefinition &a = old.gestures[g], &b = m_catalog.gestures[g];
            if (a.name != b.name || a.type != b.type || a.doc != b.doc) {
                changed = true;
                Q_EMIT gestureChanged(int(g));
            }
            for (size_t d = 0; d < a.adverbs.size(); ++d)
                if (!sameAdverb(a.adverbs[d], b.adverbs[d])) {
                    changed = true;
                    Q_EMIT adverbChanged(int(g), int(d));
                }
            for (size_t s = 0; s < a.samples.size(); ++s) {
                if (a.samples[s].position != b.samples[s].position) {
                    changed = true;
                    Q_EMIT sampleMoved(int(g), int(s));
                }
                if (a.samples[s].animation != b.samples[s].animation) {
                    changed = true;
                    Q_EMIT sampleChanged(int(g), int(s));
                }
            }
        }
    }
    if (!wasValid) Q_EMIT validityChanged(true);
    if (changed) Q_EMIT catalogChanged();
}

void CatalogDocument::rereadAnimation(const QString &name, Animation &animation)
{
    anim::Clip clip;
    formats::FormatErrors errors;
    animation.xml = {};
    animation.phaseElements.clear();
    if (!formats::parseAnimation(animation.text.text().toUtf8(), name, clip, errors) ||
        !scanXml(animation.text.text(), animation.xml)) {
        animation.xml = {};
        animation.error = errors.isEmpty() ? formats::FormatError{name, 0, 0, tr("unreadable")}
                                           : errors.constLast();
        return;
    }
    animation.error = {};
    for (int list : animation.xml.children(0, u"Phases"))
        for (int p : animation.xml.children(list, u"Phase"))
            animation.phaseElements.push_back(p);
    const bool changed = !animation.read || !samePhases(animation.phases, clip.phases);
    animation.read = true;
    animation.phases = clip.phases;
    animation.clip = std::make_shared<const anim::Clip>(std::move(clip));
    if (changed) Q_EMIT phasesChanged(name);
}

void CatalogDocument::applyEdits(const std::vector<TextEdit> &edits, bool undo)
{
    ++m_applying;
    std::vector<TextDocument *> touched;
    auto apply = [&](const TextEdit &e) {
        if (undo)
            e.text->apply(e.position, e.inserted.size(), e.removed);
        else
            e.text->apply(e.position, e.removed.size(), e.inserted);
        if (std::find(touched.begin(), touched.end(), e.text) == touched.end())
            touched.push_back(e.text);
    };
    if (undo)
        std::for_each(edits.rbegin(), edits.rend(), apply);
    else
        std::for_each(edits.begin(), edits.end(), apply);
    --m_applying;
    for (TextDocument *t : touched) {
        if (t == m_text) {
            reread();
            continue;
        }
        for (auto &[name, animation] : m_animations)
            if (&animation->text == t) {
                rereadAnimation(name, *animation);
                Q_EMIT animationTextChanged(name);
            }
    }
}

bool CatalogDocument::refuse(const QString &why)
{
    m_refusal = why;
    return false;
}

bool CatalogDocument::editable()
{
    if (const Document *d = document(); d && d->isReadOnly())
        return refuse(tr("the gestures file is open read-only: %1").arg(d->readOnlyReason()));
    if (isValid()) return true;
    return refuse(tr("the text does not read as a gestures file (line %1, column %2: %3); "
                     "fix the text first")
                      .arg(m_error.line)
                      .arg(m_error.column)
                      .arg(m_error.message));
}

bool CatalogDocument::checkGesture(int gesture)
{
    if (!editable()) return false;
    if (gesture < 0 || gesture >= int(m_catalog.gestures.size()))
        return refuse(tr("there is no gesture %1").arg(gesture));
    return true;
}

bool CatalogDocument::checkSample(int gesture, int sample)
{
    if (!checkGesture(gesture)) return false;
    if (sample < 0 || sample >= int(m_catalog.gestures[size_t(gesture)].samples.size()))
        return refuse(tr("gesture '%1' has no sample %2")
                          .arg(str(m_catalog.gestures[size_t(gesture)].name))
                          .arg(sample));
    return true;
}

bool CatalogDocument::checkAdverb(int gesture, int adverb)
{
    if (!checkGesture(gesture)) return false;
    if (adverb < 0 || adverb >= int(m_catalog.gestures[size_t(gesture)].adverbs.size()))
        return refuse(tr("gesture '%1' has no adverb %2")
                          .arg(str(m_catalog.gestures[size_t(gesture)].name))
                          .arg(adverb));
    return true;
}

bool CatalogDocument::resultReads(const std::vector<TextEdit> &edits)
{
    std::vector<TextDocument *> texts;
    for (const TextEdit &e : edits)
        if (std::find(texts.begin(), texts.end(), e.text) == texts.end()) texts.push_back(e.text);
    for (TextDocument *t : texts) {
        std::vector<TextEdit> mine;
        for (const TextEdit &e : edits)
            if (e.text == t) mine.push_back(e);
        std::sort(mine.begin(), mine.end(),
                  [](const TextEdit &a, const TextEdit &b) { return a.position > b.position; });
        QString result = t->text();
        for (const TextEdit &e : mine)
            result.replace(e.position, e.removed.size(), e.inserted);
        formats::FormatErrors errors;
        bool ok;
        if (t == m_text) {
            anim::GestureCatalog c;
            ok = formats::parseCatalog(result.toUtf8(), m_fileName, c, errors);
        } else {
            anim::Clip clip;
            ok = formats::parseAnimation(result.toUtf8(), QString(), clip, errors);
        }
        if (!ok)
            return refuse(errors.isEmpty() ? tr("the result would not read")
                                           : errors.constLast().message);
    }
    return true;
}

bool CatalogDocument::push(std::unique_ptr<CatalogCommand> command,
                           const std::vector<TextEdit> &edits)
{
    if (!resultReads(edits)) return false;
    m_refusal.clear();
    undoStack()->push(command.release());
    return true;
}

TextEdit CatalogDocument::setAttribute(int element, const QString &attribute, const QString &value)
{
    return attributeEdit(m_text, m_spans->xml.elements[size_t(element)], attribute, value);
}

MoveSampleCommand *CatalogDocument::openDrag(int gesture, int sample)
{
    QUndoStack *stack = undoStack();
    if (stack->index() == 0) return nullptr;
    auto *top = const_cast<QUndoCommand *>(stack->command(stack->index() - 1));
    if (top == nullptr || top->id() != MoveSampleCommand::kId) return nullptr;
    auto *move = static_cast<MoveSampleCommand *>(top);
    if (move->isCommitted() || move->gesture() != gesture || move->sample() != sample)
        return nullptr;
    return move;
}

bool CatalogDocument::moveSample(int gesture, int sample, const std::vector<float> &position,
                                 bool commit)
{
    if (!checkSample(gesture, sample)) return false;
    if (!std::all_of(position.begin(), position.end(), [](float v) { return std::isfinite(v); }))
        return refuse(tr("a position is made of finite numbers"));
    const Spans::Gesture &g = m_spans->gestures[size_t(gesture)];
    const int element = g.samples[size_t(sample)];
    TextEdit edit;
    if (position.empty())
        edit = removeAttributeEdit(m_text, m_spans->xml.elements[size_t(element)],
                                   QStringLiteral("position"));
    else
        edit = setAttribute(element, QStringLiteral("position"), joinNumbers(position));
    if (m_catalog.gestures[size_t(gesture)].samples[size_t(sample)].position == position ||
        !changes(edit)) {
        // Where it is already: the drag's end still ends the drag.
        if (commit)
            if (MoveSampleCommand *open = openDrag(gesture, sample)) open->commit();
        m_refusal.clear();
        return true;
    }
    std::vector<TextEdit> edits{edit};
    return push(std::make_unique<MoveSampleCommand>(this, gesture, sample, edit, commit), edits);
}

bool CatalogDocument::setSampleAnimation(int gesture, int sample, const QString &animation)
{
    if (!checkSample(gesture, sample)) return false;
    const TextEdit edit = setAttribute(m_spans->gestures[size_t(gesture)].samples[size_t(sample)],
                                       QStringLiteral("animation"), animation);
    if (!changes(edit)) return true;
    std::vector<TextEdit> edits{edit};
    return push(std::make_unique<CatalogCommand>(this, tr("Set Sample Animation"), edits), edits);
}

bool CatalogDocument::addSample(int gesture, const QString &animation,
                                const std::vector<float> &position)
{
    if (!checkGesture(gesture)) return false;
    if (!std::all_of(position.begin(), position.end(), [](float v) { return std::isfinite(v); }))
        return refuse(tr("a position is made of finite numbers"));
    const Spans::Gesture &g = m_spans->gestures[size_t(gesture)];
    const XmlElementSpan &last = m_spans->xml.elements[size_t(g.samples.back())];
    const QString &text = m_text->text();
    bool ownLine = false;
    const qsizetype start = lineStart(text, last.begin, &ownLine);
    const QString indent = ownLine ? text.mid(start, last.begin - start) : QString();
    const QString newline =
        start >= 2 && text[start - 2] == u'\r' ? QStringLiteral("\r\n") : QStringLiteral("\n");
    QString element = QStringLiteral("<Sample animation=\"%1\"").arg(escapeAttribute(animation));
    if (!position.empty()) element += QStringLiteral(" position=\"%1\"").arg(joinNumbers(position));
    element += QStringLiteral("/>");
    const TextEdit edit{m_text, last.end, QString(),
                        ownLine ? newline + indent + element : QStringLiteral(" ") + element};
    std::vector<TextEdit> edits{edit};
    return push(std::make_unique<CatalogCommand>(this, tr("Add Sample"), edits), edits);
}

bool CatalogDocument::removeSample(int gesture, int sample)
{
    if (!checkSample(gesture, sample)) return false;
    if (m_catalog.gestures[size_t(gesture)].samples.size() == 1)
        return refuse(tr("gesture '%1' needs at least one sample; add another before removing "
                         "this one")
                          .arg(str(m_catalog.gestures[size_t(gesture)].name)));
    const XmlElementSpan &e =
        m_spans->xml.elements[size_t(m_spans->gestures[size_t(gesture)].samples[size_t(sample)])];
    const QString &text = m_text->text();
    qsizetype begin = e.begin, end = e.end;
    bool ownLine = false;
    const qsizetype start = lineStart(text, e.begin, &ownLine);
    qsizetype after = end;
    while (after < text.size() && (text[after] == u' ' || text[after] == u'\t'))
        ++after;
    if (ownLine && (after == text.size() || text[after] == u'\n' || text[after] == u'\r')) {
        // The element has the line to itself: the line goes, its line break with it.
        begin = start;
        end = after;
        if (end < text.size() && text[end] == u'\r') ++end;
        if (end < text.size() && text[end] == u'\n') ++end;
    }
    const TextEdit edit{m_text, begin, text.mid(begin, end - begin), QString()};
    std::vector<TextEdit> edits{edit};
    return push(std::make_unique<CatalogCommand>(this, tr("Remove Sample"), edits), edits);
}

bool CatalogDocument::renameAdverb(int gesture, int adverb, const QString &name)
{
    if (!checkAdverb(gesture, adverb)) return false;
    if (name.trimmed().isEmpty()) return refuse(tr("an adverb needs a name"));
    const TextEdit edit = setAttribute(m_spans->gestures[size_t(gesture)].adverbs[size_t(adverb)],
                                       QStringLiteral("name"), name);
    if (!changes(edit)) return true;
    std::vector<TextEdit> edits{edit};
    return push(std::make_unique<CatalogCommand>(this, tr("Rename Adverb"), edits), edits);
}

bool CatalogDocument::setAdverbRange(int gesture, int adverb, float min, float max)
{
    if (!checkAdverb(gesture, adverb)) return false;
    if (!std::isfinite(min) || !std::isfinite(max))
        return refuse(tr("a range is made of finite numbers"));
    const anim::AdverbDimension &a = m_catalog.gestures[size_t(gesture)].adverbs[size_t(adverb)];
    const int element = m_spans->gestures[size_t(gesture)].adverbs[size_t(adverb)];
    std::vector<TextEdit> edits;
    if (a.min != min)
        edits.push_back(setAttribute(element, QStringLiteral("min"), formatNumber(min)));
    if (a.max != max)
        edits.push_back(setAttribute(element, QStringLiteral("max"), formatNumber(max)));
    edits.erase(
        std::remove_if(edits.begin(), edits.end(), [](const TextEdit &e) { return !changes(e); }),
        edits.end());
    if (edits.empty()) return true;
    return push(std::make_unique<CatalogCommand>(this, tr("Set Adverb Range"), edits), edits);
}

bool CatalogDocument::setAdverbDefault(int gesture, int adverb, float value)
{
    if (!checkAdverb(gesture, adverb)) return false;
    if (!std::isfinite(value)) return refuse(tr("a default is a finite number"));
    if (m_catalog.gestures[size_t(gesture)].adverbs[size_t(adverb)].defaultValue == value)
        return true;
    const TextEdit edit = setAttribute(m_spans->gestures[size_t(gesture)].adverbs[size_t(adverb)],
                                       QStringLiteral("default"), formatNumber(value));
    std::vector<TextEdit> edits{edit};
    return push(std::make_unique<CatalogCommand>(this, tr("Set Adverb Default"), edits), edits);
}

void CatalogDocument::setAnimationText(const QString &name, const QString &text)
{
    auto &slot = m_animations[name];
    if (slot && slot->text.text() == text) {
        slot->saved = text;
        return;
    }
    if (!slot) slot = std::make_unique<Animation>();
    resetAnimation(name, *slot, text, text);
}

void CatalogDocument::resetAnimation(const QString &name, Animation &animation, const QString &text,
                                     const QString &saved)
{
    animation.saved = saved;
    if (animation.text.text() == text && animation.read) {
        Q_EMIT animationTextChanged(name); // the modified state may have changed
        return;
    }
    // Commands that edit this file refer to its old text.
    QUndoStack *stack = undoStack();
    for (int i = 0; i < stack->count(); ++i)
        if (editsText(stack->command(i), &animation.text)) {
            stack->clear();
            break;
        }
    animation.text.resetText(text);
    rereadAnimation(name, animation);
    Q_EMIT animationTextChanged(name);
}

QStringList CatalogDocument::animations() const
{
    QStringList out;
    for (const auto &[name, animation] : m_animations)
        out << name;
    return out;
}

QString CatalogDocument::animationText(const QString &name) const
{
    const auto it = m_animations.find(name);
    return it == m_animations.end() ? QString() : it->second->text.text();
}

const std::vector<anim::Phase> *CatalogDocument::phases(const QString &name) const
{
    const auto it = m_animations.find(name);
    return it == m_animations.end() || !it->second->read ? nullptr : &it->second->phases;
}

std::shared_ptr<const anim::Clip> CatalogDocument::clip(const QString &name) const
{
    const auto it = m_animations.find(name);
    return it == m_animations.end() || !it->second->read ? nullptr : it->second->clip;
}

const std::vector<anim::Phase> *CatalogDocument::samplePhases(int gesture, int sample) const
{
    if (gesture < 0 || gesture >= int(m_catalog.gestures.size())) return nullptr;
    const anim::GestureDefinition &g = m_catalog.gestures[size_t(gesture)];
    if (sample < 0 || sample >= int(g.samples.size())) return nullptr;
    return phases(str(g.samples[size_t(sample)].animation));
}

bool CatalogDocument::isAnimationModified(const QString &name) const
{
    const auto it = m_animations.find(name);
    return it != m_animations.end() && it->second->text.text() != it->second->saved;
}

void CatalogDocument::setAnimationSaved(const QString &name)
{
    const auto it = m_animations.find(name);
    if (it != m_animations.end()) it->second->saved = it->second->text.text();
}

formats::FormatError CatalogDocument::animationError(const QString &name) const
{
    const auto it = m_animations.find(name);
    if (it == m_animations.end())
        return {name, 0, 0, tr("the animation file '%1' was not given").arg(name)};
    return it->second->error;
}

bool CatalogDocument::setPhase(const QString &name, int phase, const anim::Phase &value)
{
    const auto it = m_animations.find(name);
    if (it == m_animations.end())
        return refuse(tr("the animation file '%1' was not given").arg(name));
    Animation &animation = *it->second;
    if (animation.xml.elements.empty())
        return refuse(tr("the animation file '%1' does not read (line %2, column %3: %4); fix "
                         "it first")
                          .arg(name)
                          .arg(animation.error.line)
                          .arg(animation.error.column)
                          .arg(animation.error.message));
    if (phase < 0 || phase >= int(animation.phaseElements.size()))
        return refuse(tr("the animation file '%1' has no phase %2").arg(name).arg(phase));
    if (value.name.empty()) return refuse(tr("a phase needs a name"));
    if (!std::isfinite(value.begin) || !std::isfinite(value.end))
        return refuse(tr("a phase begins and ends at finite times"));
    const anim::Phase &old = animation.phases[size_t(phase)];
    const XmlElementSpan &e =
        animation.xml.elements[size_t(animation.phaseElements[size_t(phase)])];
    std::vector<TextEdit> edits;
    if (old.name != value.name)
        edits.push_back(attributeEdit(&animation.text, e, QStringLiteral("name"), str(value.name)));
    if (old.begin != value.begin)
        edits.push_back(
            attributeEdit(&animation.text, e, QStringLiteral("begin"), formatNumber(value.begin)));
    if (old.end != value.end)
        edits.push_back(
            attributeEdit(&animation.text, e, QStringLiteral("end"), formatNumber(value.end)));
    auto flag = [&](const QString &attribute, bool was, bool now) {
        if (was == now) return;
        edits.push_back(now ? attributeEdit(&animation.text, e, attribute, QStringLiteral("true"))
                            : removeAttributeEdit(&animation.text, e, attribute));
    };
    flag(QStringLiteral("performing"), old.performing, value.performing);
    flag(QStringLiteral("vital"), old.vital, value.vital);
    flag(QStringLiteral("vitalHold"), old.vitalHold, value.vitalHold);
    edits.erase(
        std::remove_if(edits.begin(), edits.end(), [](const TextEdit &t) { return !changes(t); }),
        edits.end());
    if (edits.empty()) return true;
    return push(std::make_unique<CatalogCommand>(this, tr("Edit Phase"), edits), edits);
}

bool CatalogDocument::setPhaseFlags(const QString &name, int phase, bool performing, bool vital,
                                    bool vitalHold)
{
    const std::vector<anim::Phase> *list = phases(name);
    if (!list || phase < 0 || phase >= int(list->size())) return setPhase(name, phase, {});
    anim::Phase value = (*list)[size_t(phase)];
    value.performing = performing;
    value.vital = vital;
    value.vitalHold = vitalHold;
    return setPhase(name, phase, value);
}

} // namespace mpml3d::studio
