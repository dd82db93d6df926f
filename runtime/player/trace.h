#pragma once

#include <QByteArray>
#include <QList>
#include <QPair>
#include <QString>

#include <functional>

class QIODevice;

namespace mpml3d::player {

/// One event of a running presentation: what the trace file, the IDE's event log and the
/// graph view's highlights are made of. Field values are JSON already.
struct TraceEvent
{
    double time = 0;
    QString kind; ///< task.start, task.preempt, action.begin, state.change, ...
    QList<QPair<QString, QString>> fields;

    TraceEvent &field(const QString &key, const QString &jsonValue);
    TraceEvent &text(const QString &key, const QString &value); ///< a JSON string
    TraceEvent &number(const QString &key, double value);

    /// One line of JSON: {"t":1.250,"ev":"task.preempt","name":"intro",...}
    QString toJsonLine() const;
};

/// Watches a player without the player knowing what it is (a trace file, the IDE).
class PlayerObserver
{
public:
    virtual ~PlayerObserver() = default;
    virtual void event(const TraceEvent &e) = 0;
};

/// Collects the JSON Lines of every event: `mpml3d run --trace` and the golden tests.
class TraceRecorder : public PlayerObserver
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
class TraceWriter : public PlayerObserver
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

/// An observer that calls a function for each event.
class FunctionObserver : public PlayerObserver
{
public:
    explicit FunctionObserver(std::function<void(const TraceEvent &)> fn) : m_fn(std::move(fn)) {}
    void event(const TraceEvent &e) override { m_fn(e); }

private:
    std::function<void(const TraceEvent &)> m_fn;
};

QString jsonString(const QString &s);

} // namespace mpml3d::player
