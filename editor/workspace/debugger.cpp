#include "debugger.h"

#include "player/playback.h"
#include "workspace.h"

namespace mpml3d::studio {

/// Turns the player's task and perception events into hits of the playing breakpoints.
class Debugger::Observer : public player::PlayerObserver
{
public:
    explicit Observer(Debugger *debugger) : m_debugger(debugger) {}

    void taskChanged(const player::TaskEvent &e) override
    {
        Breakpoint::On on;
        if (e.state == player::TaskState::Running || e.state == player::TaskState::Restarted)
            on = Breakpoint::On::Start;
        else if (e.state == player::TaskState::Preempted)
            on = Breakpoint::On::Preempt;
        else
            return;
        Hit h;
        h.on = on;
        h.element = e.task;
        h.name = e.name;
        h.time = e.time;
        h.by = e.byName;
        m_debugger->noteHit(std::move(h));
    }
    void perceptionFired(const player::PerceptionEvent &e) override
    {
        Hit h;
        h.on = Breakpoint::On::Fire;
        h.element = e.perception;
        h.name = e.name;
        h.time = e.time;
        m_debugger->noteHit(std::move(h));
    }

private:
    Debugger *m_debugger;
};

QString Debugger::Hit::message() const
{
    const QString at = QString::number(time, 'f', 3);
    switch (on) {
    case Breakpoint::On::Start:
        return tr("Breakpoint: task %1 started at %2 s (line %3). F5 continues, F10 steps.")
            .arg(name, at)
            .arg(line);
    case Breakpoint::On::Preempt:
        return (by.isEmpty() ? tr("Breakpoint: task %1 was preempted at %2 s (line %3).")
                                   .arg(name, at)
                                   .arg(line)
                             : tr("Breakpoint: task %1 was preempted by %4 at %2 s (line %3).")
                                   .arg(name, at)
                                   .arg(line)
                                   .arg(by)) +
               tr(" F5 continues, F10 steps.");
    case Breakpoint::On::Fire:
        return tr("Breakpoint: perception %1 fired at %2 s (line %3). F5 continues, F10 steps.")
            .arg(name, at)
            .arg(line);
    }
    return {};
}

Debugger::Debugger(Workspace *workspace)
    : QObject(workspace), m_workspace(workspace), m_observer(std::make_unique<Observer>(this))
{
    qRegisterMetaType<Hit>();
    workspace->playback()->addObserver(m_observer.get());
    connect(workspace->playback(), &player::Playback::pausedOnRequest, this, &Debugger::paused);
    connect(workspace, &Workspace::documentAdded, this, &Debugger::documentAdded);
    connect(workspace, &Workspace::documentClosing, this,
            [this](Document *d) { delete m_sets.take(d); });
    for (Document *d : workspace->documents())
        documentAdded(d);
}

Debugger::~Debugger()
{
    m_workspace->playback()->removeObserver(m_observer.get());
}

BreakpointSet *Debugger::breakpointsOf(const Document *document) const
{
    return m_sets.value(document, nullptr);
}

BreakpointSet *Debugger::playingBreakpoints() const
{
    return m_workspace->playback()->loaded() ? breakpointsOf(m_playing) : nullptr;
}

void Debugger::documentAdded(Document *document)
{
    auto *script = qobject_cast<ScriptDocument *>(document);
    if (!script || m_sets.contains(document)) return;
    auto *set = new BreakpointSet(this);
    m_sets.insert(document, set);
    readSidecar(script, set);
    connect(set, &BreakpointSet::changed, this, [this, script, set] { writeSidecar(script, set); });
    // Saved as another file: the breakpoints go with it (the old file keeps its own).
    connect(script, &Document::pathChanged, this,
            [this, script, set] { writeSidecar(script, set); });
}

void Debugger::readSidecar(ScriptDocument *script, BreakpointSet *set)
{
    if (script->path().isEmpty()) return;
    QString error;
    if (!set->read(BreakpointSet::sidecarPath(script->path()), &error)) Q_EMIT message(error);
}

void Debugger::writeSidecar(const ScriptDocument *script, const BreakpointSet *set)
{
    if (script->path().isEmpty()) return; // kept until the script has a file
    QString error;
    if (!set->write(BreakpointSet::sidecarPath(script->path()), &error)) Q_EMIT message(error);
}

void Debugger::prepare(ScriptDocument *document, std::shared_ptr<const plot::Plot> plot)
{
    m_playing = document;
    m_plot = std::move(plot);
    m_graph = m_plot ? plot::buildGraph(*m_plot) : plot::Graph();
    m_pendingHits.clear();
    m_lastHits.clear();
}

void Debugger::noteHit(Hit hit)
{
    player::Playback *playback = m_workspace->playback();
    if (playback->replaying() || !m_plot) return;
    const BreakpointSet *set = breakpointsOf(m_playing);
    const int n = m_graph.nodeOf(hit.element);
    if (!set || n < 0) return;
    const plot::GraphNode &node = m_graph.nodes[size_t(n)];
    if (!set->stopsAt(node.key, hit.on)) return;
    hit.node = node.key;
    hit.line = node.line;
    m_pendingHits.append(std::move(hit));
    playback->requestPause();
}

void Debugger::paused()
{
    if (m_pendingHits.isEmpty()) return;
    m_lastHits = std::exchange(m_pendingHits, {});
    const Hit &first = m_lastHits.front();
    // The line first (the caret moves there), then the element itself: the graph and the
    // editor show exactly it.
    if (m_playing) m_workspace->revealLine(m_playing, first.line);
    m_workspace->selectActivity(first.element);
    Q_EMIT hit(first);
}

bool Debugger::fireNow(int element, QString *error)
{
    player::Player *player = m_workspace->playback()->player();
    if (!player || !m_plot) {
        if (error) *error = tr("Nothing plays: start the presentation (F5) to fire a perception.");
        return false;
    }
    for (const plot::Perception &p : m_plot->perceptions())
        if (p.id == element && player->fireAtNextStep(p.name.toString())) return true;
    if (error) *error = tr("That is no perception of the presentation that plays.");
    return false;
}

} // namespace mpml3d::studio
