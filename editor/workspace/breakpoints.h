#pragma once

// Breakpoints on the plot (issue 18): on a task when it starts or is preempted, on a
// perception when it fires. Named by the plot graph's node keys ("task:greet",
// "perception:seen"; plot/graph.h), which survive edits of the script, and kept beside it
// in a sidecar file, so that they exist before a run begins and survive reloads and
// restarts. GUI-free.

#include <QList>
#include <QObject>
#include <QString>

namespace mpml3d::studio {

struct Breakpoint
{
    enum class On {
        Start,   ///< a task starts (task.start, and task.restart)
        Preempt, ///< a task is preempted (task.preempt)
        Fire,    ///< a perception fires (perception.fire)
    };
    QString node; ///< the plot graph's node key: "task:NAME" or "perception:NAME"
    On on = On::Start;
    bool enabled = true;
    friend bool operator==(const Breakpoint &, const Breakpoint &) = default;
};

/// "start", "preempt", "fire": what the sidecar file writes.
QString onName(Breakpoint::On on);
/// Whether a breakpoint `on` can be set on the node of `key` (tasks start and are
/// preempted, perceptions fire; nothing else has breakpoints).
bool breakpointFits(const QString &key, Breakpoint::On on);

/// The breakpoints of one script, with a switch that disables them all at once. Every
/// change emits changed() (the views redraw their marks, the owner writes the file).
class BreakpointSet : public QObject
{
    Q_OBJECT

public:
    using QObject::QObject;

    const QList<Breakpoint> &breakpoints() const { return m_breakpoints; }
    bool isEmpty() const { return m_breakpoints.isEmpty(); }
    /// The breakpoint on `node` at `on`, null if there is none.
    const Breakpoint *find(const QString &node, Breakpoint::On on) const;
    /// Whether a run stops there: the breakpoint exists, is enabled, and not all are off.
    bool stopsAt(const QString &node, Breakpoint::On on) const;

    /// Adds (enabled) or removes the breakpoint; false if it does not fit the node
    /// (breakpointFits()) or nothing changed.
    bool set(const QString &node, Breakpoint::On on, bool present);
    /// Adds the breakpoint if it is not there, else removes it; false if it does not fit.
    bool toggle(const QString &node, Breakpoint::On on);
    /// Enables or disables one breakpoint (kept in the set either way).
    bool setEnabled(const QString &node, Breakpoint::On on, bool enabled);
    /// Disables every breakpoint at once (each keeps its own enabled state) or enables them
    /// again.
    void setAllDisabled(bool disabled);
    bool allDisabled() const { return m_allDisabled; }
    void clear();

    /// The sidecar file of a script: `FILE.mpml3d.breakpoints` beside it.
    static QString sidecarPath(const QString &scriptPath);
    /// Sidecar files larger than this are refused.
    static constexpr qint64 kMaxBytes = 1 << 20;

    /// Replaces the set with what the file holds (no file: an empty set, true). A file
    /// that cannot be read or is not a breakpoints file leaves the set empty and says why in
    /// `error` (the file, the line and column where it goes wrong, how to fix it); entries
    /// that make no sense (an unknown node kind or event) are left out and named there too,
    /// while the good ones are kept. False when anything was wrong. Never emits changed().
    bool read(const QString &path, QString *error);
    /// Writes the set atomically (QSaveFile); an empty set removes the file.
    bool write(const QString &path, QString *error) const;
    /// The file's text for the set: {"version": 1, "allDisabled": false, "breakpoints":
    /// [{"node": "task:greet", "on": "start", "enabled": true}, ...]}.
    QByteArray toJson() const;

Q_SIGNALS:
    void changed();

private:
    Breakpoint *findMutable(const QString &node, Breakpoint::On on);

    QList<Breakpoint> m_breakpoints;
    bool m_allDisabled = false;
};

} // namespace mpml3d::studio
