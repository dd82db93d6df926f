#pragma once

#include "breakpoints.h"
#include "player/events.h"
#include "plot/graph.h"

#include <QHash>
#include <QObject>
#include <QPointer>

#include <memory>

namespace mpml3d::studio {

class Document;
class ScriptDocument;
class Workspace;

/// The debugger of a running plot (issue 18), GUI-free: each script's breakpoints (kept
/// in its sidecar file, read when the document opens and written whenever they change),
/// the observer that pauses the playback at exactly the step in which one is hit, and
/// "Fire now". When a breakpoint is hit, the playback pauses once the step returns (the
/// player is never changed: continued, the run gives the trace an uninterrupted one
/// gives), the element is selected in the workspace (the graph and the editor show it),
/// its line revealed, and hit() says what it was. A run played again (Playback::seek)
/// stops at nothing.
class Debugger : public QObject
{
    Q_OBJECT

public:
    explicit Debugger(Workspace *workspace);
    ~Debugger() override;

    /// The breakpoints of a script of the workspace (read from its sidecar file when it was
    /// added); null for another document. Changing them writes the file.
    BreakpointSet *breakpointsOf(const Document *document) const;
    /// The breakpoints of the run that plays (its document's), null when nothing plays.
    BreakpointSet *playingBreakpoints() const;

    /// What a breakpoint stopped at.
    struct Hit
    {
        Breakpoint::On on = Breakpoint::On::Start;
        QString node;     ///< its key
        int element = -1; ///< the task or perception (its element in the checked document)
        QString name;
        int line = 0; ///< its start tag's line
        double time = 0;
        QString by; ///< Preempt: the task that preempts it
        /// "Breakpoint: task greet started at 2.350 s" and the like.
        QString message() const;
    };
    /// The breakpoints hit in the step the playback last paused at (in event order).
    const QList<Hit> &lastHits() const { return m_lastHits; }

    /// Makes a perception of the running plot fire at the next step, as if its condition
    /// became true (Player::fireAtNextStep: an input, replayed when the run is played
    /// again). `element` is the perception's element in the playing document. False (and
    /// `error` says why) when nothing plays or it is no perception of the run.
    bool fireNow(int element, QString *error = nullptr);

    /// Called by the workspace before a run of `document` loads: what its breakpoints are
    /// on (the playing plot's ids).
    void prepare(ScriptDocument *document, std::shared_ptr<const plot::Plot> plot);

Q_SIGNALS:
    /// The playback paused at a breakpoint: `hit` is the first of lastHits().
    void hit(const mpml3d::studio::Debugger::Hit &hit);
    /// A breakpoints file could not be read or written (why, for the status bar).
    void message(const QString &text);

private:
    class Observer;
    void documentAdded(Document *document);
    void readSidecar(ScriptDocument *script, BreakpointSet *set);
    void writeSidecar(const ScriptDocument *script, const BreakpointSet *set);
    void noteHit(Hit hit);
    void paused();

    Workspace *m_workspace;
    std::unique_ptr<Observer> m_observer;
    QHash<const Document *, BreakpointSet *> m_sets; ///< children of this
    QPointer<ScriptDocument> m_playing;
    std::shared_ptr<const plot::Plot> m_plot;
    plot::Graph m_graph;
    QList<Hit> m_pendingHits, m_lastHits;
};

} // namespace mpml3d::studio

Q_DECLARE_METATYPE(mpml3d::studio::Debugger::Hit)
