#pragma once

#include "player/events.h"

#include <QByteArray>
#include <QList>
#include <QString>

#include <functional>

class QIODevice;

namespace mpml3d::player {

/// One line of the JSON trace of a running presentation: what `mpml3d run --trace` writes,
/// the golden tests compare and the IDE's event log shows. Made from a typed event
/// (events.h) by toTrace(); each field keeps its value as JSON and as plain text.
struct TraceEvent
{
    double time = 0;
    QString kind;      ///< task.start, task.preempt, action.begin, state.change, ...
    int activity = -1; ///< the activity (or perception) it is about, -1 if none; not written
    struct Field
    {
        QString key;
        QString json; ///< the value as JSON: "calm", 0.3, true
        QString text; ///< the value as shown: calm, 0.3, true
    };
    QList<Field> fields;

    TraceEvent &field(const QString &key, const QString &jsonValue); ///< shown as is
    TraceEvent &text(const QString &key, const QString &value);      ///< a JSON string
    TraceEvent &number(const QString &key, double value);
    /// The plain value of a field, empty if there is none.
    QString value(QStringView key) const;

    /// One line of JSON: {"t":1.250,"ev":"task.preempt","name":"intro",...}
    QString toJsonLine() const;
};

/// The trace lines of the typed events; each function gives the line of one event.
/// Events without a line (a task queued, a link firing, speech started) have no function.
TraceEvent toTrace(const TaskEvent &e); ///< not for TaskState::Queued
TraceEvent toTrace(const ActionEvent &e);
TraceEvent toTrace(const SubactionEvent &e);
TraceEvent toTrace(const PerceptionEvent &e);
TraceEvent toTrace(const StateChangeEvent &e);
TraceEvent toTrace(const WordEvent &e);
TraceEvent toTrace(const GestureEvent &e);
TraceEvent toTrace(const TransitionEvent &e);
TraceEvent toTrace(const DeferredEvent &e);
TraceEvent toTrace(const DiagnosticEvent &e);

/// An observer of the trace's lines: it turns each typed event that has a line into a
/// TraceEvent and hands it to event().
class TraceObserver : public PlayerObserver
{
public:
    virtual void event(const TraceEvent &e) = 0;

    void taskChanged(const TaskEvent &e) override;
    void actionChanged(const ActionEvent &e) override { event(toTrace(e)); }
    void subaction(const SubactionEvent &e) override { event(toTrace(e)); }
    void perceptionFired(const PerceptionEvent &e) override { event(toTrace(e)); }
    void stateChanged(const StateChangeEvent &e) override { event(toTrace(e)); }
    void speechWord(const WordEvent &e) override { event(toTrace(e)); }
    void gesture(const GestureEvent &e) override { event(toTrace(e)); }
    void transition(const TransitionEvent &e) override { event(toTrace(e)); }
    void deferred(const DeferredEvent &e) override { event(toTrace(e)); }
    void diagnostic(const DiagnosticEvent &e) override { event(toTrace(e)); }
};

/// Collects the JSON Lines of every event: `mpml3d run --trace` and the golden tests.
class TraceRecorder : public TraceObserver
{
public:
    void event(const TraceEvent &e) override { m_lines += e.toJsonLine() + u'\n'; }
    const QString &lines() const { return m_lines; }

private:
    QString m_lines;
};

/// Streams the JSON Lines of the events to a device (a file, stdout) as they happen:
/// `mpml3d run`. Memory stays bounded however long the run: lines wait in a buffer of
/// about 64 KiB at most, and flush() (which the caller calls often, e.g. after each step)
/// hands them on, so that a run that is killed leaves the trace up to about then.
class TraceWriter : public TraceObserver
{
public:
    /// `device` is open for writing and outlives the writer.
    explicit TraceWriter(QIODevice *device) : m_device(device) {}
    ~TraceWriter() override { flush(); }

    void event(const TraceEvent &e) override;
    /// Writes what is buffered; false (and error() says why) once a write failed, after
    /// which events are dropped.
    bool flush();
    bool failed() const { return m_failed; }
    QString error() const;

private:
    QIODevice *m_device;
    QByteArray m_buffer;
    bool m_failed = false;
};

/// An observer that calls a function for each trace line.
class FunctionObserver : public TraceObserver
{
public:
    explicit FunctionObserver(std::function<void(const TraceEvent &)> fn) : m_fn(std::move(fn)) {}
    void event(const TraceEvent &e) override { m_fn(e); }

private:
    std::function<void(const TraceEvent &)> m_fn;
};

QString jsonString(const QString &s);

} // namespace mpml3d::player
