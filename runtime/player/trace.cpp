#include "trace.h"

#include <QIODevice>

#include <cmath>

namespace mpml3d::player {

QString jsonString(const QString &s)
{
    QString out;
    out.reserve(s.size() + 2);
    out += u'"';
    for (QChar c : s) {
        switch (c.unicode()) {
        case u'"':
            out += QStringLiteral("\\\"");
            break;
        case u'\\':
            out += QStringLiteral("\\\\");
            break;
        case u'\n':
            out += QStringLiteral("\\n");
            break;
        case u'\r':
            out += QStringLiteral("\\r");
            break;
        case u'\t':
            out += QStringLiteral("\\t");
            break;
        default:
            if (c.unicode() < 0x20)
                out += QStringLiteral("\\u%1").arg(c.unicode(), 4, 16, QLatin1Char('0'));
            else
                out += c;
        }
    }
    out += u'"';
    return out;
}

static QString jsonNumber(double v)
{
    if (!std::isfinite(v)) return QStringLiteral("null");
    if (v == std::floor(v) && std::fabs(v) < 1e15) return QString::number(qint64(v));
    return QString::number(v, 'g', 10);
}

TraceEvent &TraceEvent::field(const QString &key, const QString &jsonValue)
{
    fields.append({key, jsonValue, jsonValue});
    return *this;
}

TraceEvent &TraceEvent::text(const QString &key, const QString &value)
{
    fields.append({key, jsonString(value), value});
    return *this;
}

TraceEvent &TraceEvent::number(const QString &key, double value)
{
    const QString n = jsonNumber(value);
    fields.append({key, n, n});
    return *this;
}

QString TraceEvent::value(QStringView key) const
{
    for (const Field &f : fields)
        if (f.key == key) return f.text;
    return {};
}

QString TraceEvent::toJsonLine() const
{
    QString line = QStringLiteral("{\"t\":%1,\"ev\":%2").arg(time, 0, 'f', 3).arg(jsonString(kind));
    for (const Field &f : fields)
        line += QStringLiteral(",%1:%2").arg(jsonString(f.key), f.json);
    line += u'}';
    return line;
}

namespace {

TraceEvent traceEvent(double time, const char *kind, int activity)
{
    TraceEvent e;
    e.time = time;
    e.kind = QString::fromLatin1(kind);
    e.activity = activity;
    return e;
}

/// What the trace writes of an action (or other activity): its name, entity, command, line.
void describe(TraceEvent &e, const ActivityRef &a)
{
    if (!a.name.isEmpty()) e.text(QStringLiteral("name"), a.name);
    if (!a.command.isEmpty()) {
        e.text(QStringLiteral("entity"), a.entity);
        e.text(QStringLiteral("command"), a.command);
    }
    e.number(QStringLiteral("line"), a.line);
}

const QString kTrue = QStringLiteral("true");

} // namespace

TraceEvent toTrace(const TaskEvent &e)
{
    static const char *const kinds[] = {"task.queue",   "task.start", "task.preempt", "task.resume",
                                        "task.restart", "task.end",   "task.stop"};
    TraceEvent t = traceEvent(e.time, kinds[int(e.state)], e.task);
    t.text(QStringLiteral("name"), e.name).text(QStringLiteral("manager"), e.manager);
    switch (e.state) {
    case TaskState::Running:
    case TaskState::Resumed:
    case TaskState::Restarted:
    case TaskState::Queued:
        t.number(QStringLiteral("priority"), e.priority);
        break;
    case TaskState::Preempted:
        t.text(QStringLiteral("by"), e.byName);
        break;
    case TaskState::Ended:
    case TaskState::Stopped:
        break;
    }
    return t;
}

TraceEvent toTrace(const ActionEvent &e)
{
    TraceEvent t = traceEvent(e.time, e.state == ActionState::Began ? "action.begin" : "action.end",
                              e.action.id);
    describe(t, e.action);
    if (e.state == ActionState::Stopped) t.field(QStringLiteral("stopped"), kTrue);
    return t;
}

TraceEvent toTrace(const SubactionEvent &e)
{
    TraceEvent t = traceEvent(e.time, e.begin ? "subaction.begin" : "subaction.end", e.action.id);
    describe(t, e.action);
    t.number(QStringLiteral("index"), e.index + 1)
        .text(e.word ? QStringLiteral("word") : QStringLiteral("phase"), e.label);
    if (e.stopped) t.field(QStringLiteral("stopped"), kTrue);
    return t;
}

TraceEvent toTrace(const PerceptionEvent &e)
{
    TraceEvent t = traceEvent(e.time, "perception.fire", e.perception);
    t.text(QStringLiteral("name"), e.name);
    return t;
}

TraceEvent toTrace(const StateChangeEvent &e)
{
    TraceEvent t = traceEvent(e.time, "state.change", -1);
    t.text(QStringLiteral("entity"), e.entity).text(QStringLiteral("state"), e.state);
    t.fields.append({QStringLiteral("value"), e.value.toJson(),
                     e.value.type == lang::StateType::String ? e.value.text : e.value.toJson()});
    return t;
}

TraceEvent toTrace(const WordEvent &e)
{
    TraceEvent t = traceEvent(e.time, "speech.word", e.action);
    t.text(QStringLiteral("entity"), e.entity)
        .number(QStringLiteral("index"), double(e.index + 1))
        .text(QStringLiteral("word"), e.word);
    return t;
}

TraceEvent toTrace(const GestureEvent &e)
{
    TraceEvent t = traceEvent(e.time, e.begin ? "gesture.begin" : "gesture.end", e.action);
    t.text(QStringLiteral("entity"), e.entity).text(QStringLiteral("gesture"), e.gesture);
    for (const GestureEvent::Adverb &a : e.adverbs) {
        t.number(a.name, a.value);
        for (const QString &p : a.boundTo)
            t.text(a.name + QStringLiteral("BoundTo"), p);
    }
    if (!e.begin && e.interrupted) t.field(QStringLiteral("interrupted"), kTrue);
    return t;
}

TraceEvent toTrace(const TransitionEvent &e)
{
    TraceEvent t = traceEvent(e.time, "gesture.transition", -1);
    const std::string_view variant = anim::variantName(e.variant);
    t.text(QStringLiteral("entity"), e.entity)
        .text(QStringLiteral("from"), e.from)
        .text(QStringLiteral("to"), e.to)
        .text(QStringLiteral("variant"),
              QString::fromUtf8(variant.data(), qsizetype(variant.size())))
        .number(QStringLiteral("duration"), std::round(e.duration * 1e4) / 1e4);
    return t;
}

TraceEvent toTrace(const DeferredEvent &e)
{
    TraceEvent t = traceEvent(e.time, "gesture.deferred", e.action);
    t.text(QStringLiteral("entity"), e.entity)
        .text(QStringLiteral("gesture"), e.gesture)
        .text(QStringLiteral("phase"), e.phase);
    return t;
}

TraceEvent toTrace(const DiagnosticEvent &e)
{
    TraceEvent t = traceEvent(e.time, "diag", e.activity);
    t.text(QStringLiteral("message"), e.message);
    if (e.line > 0) t.number(QStringLiteral("line"), e.line);
    return t;
}

void TraceObserver::taskChanged(const TaskEvent &e)
{
    if (e.state != TaskState::Queued) event(toTrace(e));
}

void TraceWriter::event(const TraceEvent &e)
{
    if (m_failed) return;
    m_buffer += e.toJsonLine().toUtf8();
    m_buffer += '\n';
    if (m_buffer.size() >= 64 * 1024) flush();
}

bool TraceWriter::flush()
{
    if (m_failed) return false;
    if (!m_buffer.isEmpty()) {
        m_failed = m_device->write(m_buffer) != m_buffer.size();
        m_buffer.resize(0); // keeps its capacity for the next lines
    }
    return !m_failed;
}

QString TraceWriter::error() const
{
    return m_device->errorString();
}

} // namespace mpml3d::player
