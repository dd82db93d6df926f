#include "player_p.h"

#include "mpml/validator.h"

#include <cmath>

namespace mpml3d::player {

using namespace detail;
using lang::ElementKind;

Player::Player(std::shared_ptr<const plot::Plot> plot, Options options)
    : m_plot(std::move(plot)), m_doc(m_plot->document()), m_options(options), m_random(options.seed)
{
    m_states = std::make_unique<StateStore>(*m_doc);
    m_perceptions = std::make_unique<plot::Perceptions>(*m_doc, *m_states);
    m_states->setChangeCallback(
        [this](int slot, const StateValue &old) { stateChanged(slot, old); });
    build();
}

Player::Player(std::shared_ptr<const Document> document, Options options)
    : Player(Validator().check(std::move(document)).plot, options)
{
}

Player::~Player()
{
    waitForReloads(); // a worker may still use the cache for this player
}

void Player::setInput(const InputScript &input)
{
    m_input = input.events;
    m_initialInput = input.events;
    m_nextInput = 0;
}

void Player::noteOutside(OutsideInput input)
{
    if (!m_replaying) m_replay.clear(); // the run goes another way from here
    input.step = m_steps;
    m_outside.push_back(std::move(input));
}

void Player::replayDue()
{
    m_replaying = true;
    while (!m_replay.empty() && m_replay.front().step <= m_steps) {
        OutsideInput in = std::move(m_replay.front());
        m_replay.pop_front();
        switch (in.kind) {
        case OutsideInput::Kind::Inject:
            inject(std::move(in.input));
            break;
        case OutsideInput::Kind::Fire:
            fire(in.name);
            break;
        case OutsideInput::Kind::Gesture:
            playGesture(in.name, in.gesture);
            break;
        }
    }
    m_replaying = false;
}

std::unique_ptr<Player> Player::rerun() const
{
    auto p = std::make_unique<Player>(m_plot, m_options);
    p->m_input = m_initialInput;
    p->m_initialInput = m_initialInput;
    p->m_replay.assign(m_outside.begin(), m_outside.end());
    p->m_replay.insert(p->m_replay.end(), m_replay.begin(), m_replay.end());
    return p;
}

bool Player::fireAtNextStep(const QString &perception)
{
    for (int p = 0; p < m_perceptions->count(); ++p)
        if (m_perceptions->name(p) == perception) {
            InputEvent e;
            // The next step's time exactly: the step applies it among its own events at
            // that time, as it would the line of an input file.
            e.time = double(m_steps + 1) * m_options.step;
            e.perception = perception;
            inject(std::move(e));
            return true;
        }
    return false;
}

void Player::inject(InputEvent e)
{
    OutsideInput note;
    note.input = e;
    noteOutside(std::move(note));
    e.time = std::max(e.time, m_time);
    auto at = std::upper_bound(m_input.begin() + qsizetype(m_nextInput), m_input.end(), e.time,
                               [](double t, const InputEvent &x) { return t < x.time; });
    m_input.insert(at, std::move(e));
}

bool Player::fire(const QString &perception)
{
    for (int p = 0; p < m_perceptions->count(); ++p)
        if (m_perceptions->name(p) == perception) {
            OutsideInput note;
            note.kind = OutsideInput::Kind::Fire;
            note.name = perception;
            noteOutside(std::move(note));
            react([this, p] { firePerception(p); });
            return true;
        }
    return false;
}

void Player::build()
{
    const plot::Plot &plot = *m_plot;
    // Managers: the scene's first, then one per entity in declaration order.
    for (const plot::Manager &m : plot.managers()) {
        m_managerOf.insert(m.name.toString(), int(m_managers.size()));
        m_managers.push_back({m.name.toString(), -1, {}});
    }
    // Activities: every task of the body with what it holds, in document order.
    std::function<int(const plot::Activity &, int)> add = [&](const plot::Activity &p,
                                                              int parent) -> int {
        Activity a;
        a.element = p.id;
        a.kind = p.kind;
        a.name = p.name.toString();
        a.parent = parent;
        a.hasStartOn = p.waitsForStart;
        if (a.kind == ElementKind::Task) {
            a.priority = p.priority;
            a.manager = p.manager;
            a.restart = p.resume == plot::Resume::Restart;
        }
        if (p.condition) a.condition = plot::Condition::compile(*p.condition, *m_states);
        a.weight = p.weight;
        a.command = p.command;
        a.spec = p.spec;
        const int index = int(m_activities.size());
        m_activities.push_back(std::move(a));
        m_ofElement.insert(p.id, index);
        for (int c : p.children) {
            const int ci = add(*plot.activity(c), index);
            m_activities[size_t(index)].children.push_back(ci);
        }
        return index;
    };
    for (int t : plot.tasks())
        add(*plot.activity(t), -1);
    // Channels: four per declared entity.
    QHash<QString, int> &channelBase = m_channelBase;
    for (size_t e = 1; e < plot.entities().size(); ++e) {
        channelBase.insert(plot.entities()[e].name.toString(), int(m_channels.size()));
        m_channels.resize(m_channels.size() + 4);
    }
    for (Activity &a : m_activities) {
        const plot::Activity &p = *plot.activity(a.element);
        if (p.task >= 0) a.task = m_ofElement.value(p.task, -1);
        if (!a.command) continue;
        const ChannelKind k = channelOf(a.spec);
        if (k != ChannelKind::None && p.entity > 0)
            a.channel =
                channelBase.value(plot.entities()[size_t(p.entity)].name.toString()) + int(k) - 1;
    }
    // Each entity's voice, looked up once.
    for (size_t e = 1; e < plot.entities().size(); ++e)
        if (const QStringView voice = plot.entities()[e].property(u"voice"); !voice.isNull())
            m_voices.insert(plot.entities()[e].name.toString(), voice.toString());
    // Their rate, pitch and volume.
    for (size_t e = 1; e < plot.entities().size(); ++e) {
        speech::Prosody p;
        const auto number = [&](QStringView name, int fallback) {
            const QStringView v = plot.entities()[e].property(name);
            bool ok = false;
            const double d = v.isNull() ? 0 : v.toDouble(&ok);
            return ok && std::isfinite(d) ? int(std::lround(d)) : fallback;
        };
        p.rate = number(u"rate", 0);
        p.pitch = number(u"pitch", -1);
        p.volume = number(u"volume", -1);
        if (!p.isDefault()) m_prosody.insert(plot.entities()[e].name.toString(), p);
    }
    // What the script says in so many words is synthesized ahead, in document order.
    if (m_options.synthesizeAhead) {
        for (const Activity &a : m_activities) {
            if (!a.command || !a.spec || a.spec->name != u"speak") continue;
            for (const script::Argument &arg : a.command->args) {
                if (!arg.name.isEmpty()) continue;
                if (arg.value.kind == script::Value::Kind::String) {
                    const QString text = arg.value.text.toString();
                    const QString voice = m_voices.value(a.command->entity.toString());
                    const speech::Prosody prosody = prosodyOf(*a.command);
                    speech::prefetch(text, voice, prosody);
                    m_ahead.push_back({text, voice, prosody});
                }
                break;
            }
        }
    }
    loadBodies();
    // Links, keyed by the source element (phases by name: the body's catalog numbers them).
    for (const plot::Link &l : plot.links()) {
        if (l.kind == plot::Link::Kind::StartImmediately) continue;
        const int target = m_ofElement.value(l.target, -1);
        const bool perception = l.point == plot::Link::Point::Fires;
        const int source = perception ? -1 : m_ofElement.value(l.source, -1);
        if (target < 0 || (!perception && source < 0)) continue;
        Link link{target, l.kind == plot::Link::Kind::StopOn,
                  perception ? 2 : (l.point == plot::Link::Point::End ? 1 : 0), l.subaction};
        if (!perception && l.subaction < 0 && !l.label.isEmpty())
            link.index = phaseIndex(source, l.label);
        m_links.insert({l.source, link});
    }
}

TraceEvent Player::event(const char *kind) const
{
    TraceEvent e;
    e.time = m_time;
    e.kind = QString::fromLatin1(kind);
    return e;
}

ActivityRef Player::ref(int activity) const
{
    const Activity &a = m_activities[size_t(activity)];
    ActivityRef r;
    r.id = a.element;
    r.name = a.name;
    if (a.command) {
        r.entity = a.command->entity.toString();
        r.command = a.command->name.toString();
    }
    r.line = int(m_doc->range(m_doc->element(a.element).startTag).start.line);
    return r;
}

void Player::notifyTask(TaskState state, int task, int by)
{
    const Activity &t = m_activities[size_t(task)];
    TaskEvent e;
    e.time = m_time;
    e.state = state;
    e.task = t.element;
    e.name = t.name;
    e.manager = m_managers[size_t(t.manager)].name;
    e.priority = t.priority;
    if (by >= 0) {
        e.by = m_activities[size_t(by)].element;
        e.byName = m_activities[size_t(by)].name;
    }
    notify(&PlayerObserver::taskChanged, e);
}

bool Player::cascadeAllowed(int element)
{
    // Counted per step, not per instant: a loop that lets a tiny time pass (wait(1e-12))
    // runs on in one step just the same.
    if (m_cascadeStep != m_steps) {
        m_cascadeStep = m_steps;
        m_cascade = 0;
        m_runawayReported = false;
    }
    if (++m_cascade <= m_options.eventsPerStep) return true;
    if (!m_runawayReported) {
        m_runawayReported = true;
        DiagnosticEvent d;
        d.time = m_time;
        d.kind = DiagnosticEvent::Kind::Runaway;
        d.message = QStringLiteral("runaway loop: more than %1 events within one step (%2 s) at "
                                   "t=%3; the rest of this step is dropped")
                        .arg(m_options.eventsPerStep)
                        .arg(m_options.step)
                        .arg(m_time, 0, 'f', 3);
        d.line = int(m_doc->range(m_doc->element(element).startTag).start.line);
        d.activity = element;
        notify(&PlayerObserver::diagnostic, d);
    }
    return false;
}

void Player::start()
{
    m_time = 0;
    for (Activity &a : m_activities)
        a.phase.follow(&m_time);
    for (const TraceEvent &b : m_buildDiagnostics) {
        DiagnosticEvent d;
        d.time = b.time;
        d.kind = DiagnosticEvent::Kind::Build;
        d.message = b.value(u"message");
        notify(&PlayerObserver::diagnostic, d);
    }
    m_buildDiagnostics.clear();
    if (m_plot->body() < 0) return;
    for (const plot::Link &l : m_plot->links()) {
        if (l.kind != plot::Link::Kind::StartImmediately) break; // they come first
        const int task = m_ofElement.value(l.target, -1);
        if (l.source == m_plot->body() && task >= 0) enqueueTask(task);
    }
    drain();
    // Input at time 0 happens before the first step.
    while (m_nextInput < m_input.size() && m_input[m_nextInput].time <= 0) {
        applyInput(m_input[m_nextInput++]);
        drain();
    }
}

void Player::applyInput(const InputEvent &e)
{
    if (!e.perception.isEmpty()) {
        for (int p = 0; p < m_perceptions->count(); ++p)
            if (m_perceptions->name(p) == e.perception) firePerception(p);
        return;
    }
    const int slot = m_states->slot(e.entity, e.state);
    if (slot < 0) return;
    const StateValue v =
        e.value.type == InputValue::Type::Number ? StateValue::fromNumber(e.value.number)
        : e.value.type == InputValue::Type::Bool ? StateValue::fromBool(e.value.boolean)
                                                 : StateValue::fromText(e.value.text);
    setState(slot, v, e.state == u"saysWord"); // a word said twice is two events
}

void Player::schedule(double time, std::function<void()> fn)
{
    m_timers.insert({{time, m_sequence++}, std::move(fn)});
}

void Player::step()
{
    replayDue();
    // Step times are multiples of the step, not sums that drift.
    const double until = double(++m_steps) * m_options.step;
    // Timers and input in time order; input first at equal times.
    for (;;) {
        const double timer = m_timers.empty() ? INFINITY : m_timers.begin()->first.first;
        const double input = m_nextInput < m_input.size() ? m_input[m_nextInput].time : INFINITY;
        const double next = std::min(timer, input);
        if (next > until + 1e-12) break;
        m_time = std::max(m_time, next);
        if (input <= timer) {
            applyInput(m_input[m_nextInput++]);
        } else {
            auto fn = std::move(m_timers.begin()->second);
            m_timers.erase(m_timers.begin());
            fn();
        }
        drain();
    }
    m_time = until;
    // The bodies move on; what their gestures did is reported at the step's time.
    updateBodies(m_options.step);
    drain();
    // Ramps sample at the step's time.
    for (size_t i = 0; i < m_ramps.size();) {
        Ramp r = m_ramps[i];
        const double u = std::clamp((m_time - r.begin) / (r.end - r.begin), 0.0, 1.0);
        if (u >= 1.0) {
            m_ramps.erase(m_ramps.begin() + qsizetype(i));
            continue; // the ramp's end timer sets the final value
        }
        // from·(1−u) + to·u: exact at both ends and at decimal midpoints such as 0.6.
        setState(r.slot, StateValue::fromNumber(r.from * (1.0 - u) + r.to * u));
        ++i;
    }
    drain();
}

speech::Prosody Player::prosodyOf(const script::Command &c) const
{
    speech::Prosody own;
    for (const script::Argument &arg : c.args) {
        if (arg.value.kind != script::Value::Kind::Number || !std::isfinite(arg.value.number))
            continue;
        const int v = int(std::lround(std::clamp(arg.value.number, -1e6, 1e6)));
        if (arg.name == u"rate") own.rate = std::max(1, v);
        if (arg.name == u"pitch") own.pitch = std::max(0, v);
        if (arg.name == u"volume") own.volume = std::max(0, v);
    }
    return own.over(m_prosody.value(c.entity.toString()));
}

bool Player::synthesizing() const
{
    while (!m_ahead.empty() &&
           speech::synthesized(m_ahead.back().text, m_ahead.back().voice, m_ahead.back().prosody))
        m_ahead.pop_back();
    return !m_ahead.empty();
}

bool Player::finished() const
{
    if (!m_timers.empty() || !m_ramps.empty() || m_nextInput < m_input.size()) return false;
    for (const Manager &m : m_managers)
        if (m.running >= 0 || !m.waiting.empty()) return false;
    return true;
}

void Player::setState(int slot, StateValue v, bool event)
{
    m_states->set(slot, std::move(v), event);
}

void Player::stateChanged(int slot, const StateValue &old)
{
    const StateStore::Slot &s = m_states->at(slot);
    StateChangeEvent e;
    e.time = m_time;
    e.slot = slot;
    e.entity = s.entity;
    e.state = s.state;
    e.old = old;
    e.value = s.value;
    notify(&PlayerObserver::stateChanged, e);
    bindingsChanged(slot);
    std::vector<int> fired;
    m_perceptions->stateChanged(slot, old, *m_states, fired);
    for (int p : fired)
        firePerception(p);
}

void Player::firePerception(int p)
{
    const int element = m_perceptions->element(p);
    if (!cascadeAllowed(element)) return;
    PerceptionEvent e;
    e.time = m_time;
    e.perception = element;
    e.name = m_perceptions->name(p);
    notify(&PlayerObserver::perceptionFired, e);
    fireEvent(element, 2, -1, false);
}

void Player::fireEvent(int sourceElement, int point, int index, bool /*unused*/)
{
    auto [first, last] = m_links.equal_range(sourceElement);
    std::vector<Link> links;
    for (auto it = first; it != last; ++it)
        if (it->second.point == point && it->second.index == index) links.push_back(it->second);
    for (const Link &l : links) {
        react([this, l, sourceElement] {
            Activity &target = m_activities[size_t(l.target)];
            notify(&PlayerObserver::linkFired,
                   LinkEvent{m_time, sourceElement, target.element, l.stop,
                             LinkEvent::Point(l.point), l.index});
            if (l.stop) {
                if (target.phase == Phase::Running || target.phase == Phase::Queued ||
                    target.phase == Phase::Waiting)
                    stopActivity(l.target);
            } else if (target.kind == ElementKind::Task) {
                enqueueTask(l.target);
            } else if (target.phase == Phase::Waiting && cascadeAllowed(target.element)) {
                startActivity(l.target);
            }
        });
    }
}

void Player::react(std::function<void()> fn)
{
    m_reactions.push_back(std::move(fn));
    drain();
}

void Player::later(std::function<void()> fn)
{
    m_reactions.push_back(std::move(fn));
}

void Player::drain()
{
    if (m_draining) return;
    m_draining = true;
    while (!m_reactions.empty()) {
        auto next = std::move(m_reactions.front());
        m_reactions.pop_front();
        next();
    }
    m_draining = false;
}

// ---- tasks and managers -------------------------------------------------------------------

void Player::enqueueTask(int task)
{
    Activity &t = m_activities[size_t(task)];
    if (!cascadeAllowed(t.element)) return;
    if (t.phase == Phase::Running || t.phase == Phase::Queued) return; // already started
    Manager &m = m_managers[size_t(t.manager)];
    t.cursor = 0;
    t.started = false;
    t.preempted = false;
    if (m.running < 0 && m.waiting.empty()) {
        runTask(task, false);
        return;
    }
    if (m.running < 0) {
        // The manager is between two tasks: the hand-over is pending in the reaction queue
        // and takes the first of those waiting, this one in its place by priority.
        t.phase = Phase::Queued;
        m.waiting.insert(
            std::find_if(m.waiting.begin(), m.waiting.end(),
                         [&](int w) { return m_activities[size_t(w)].priority < t.priority; }),
            task);
        notifyTask(TaskState::Queued, task);
        handOver(t.manager);
        return;
    }
    Activity &running = m_activities[size_t(m.running)];
    if (t.priority > running.priority) {
        const int preempted = m.running;
        notifyTask(TaskState::Preempted, preempted, task);
        // Interrupt what runs; the task waits to resume at the interrupted child (its
        // phase changes first, so that the stopped child does not advance it).
        running.phase = Phase::Queued;
        running.preempted = true;
        for (int c : running.children)
            if (m_activities[size_t(c)].phase == Phase::Running ||
                m_activities[size_t(c)].phase == Phase::Waiting ||
                m_activities[size_t(c)].phase == Phase::Queued)
                stopActivity(c);
        m.running = -1;
        // It goes back ahead of the waiting tasks of its own priority: it was first.
        auto pos = std::find_if(m.waiting.begin(), m.waiting.end(), [&](int w) {
            return m_activities[size_t(w)].priority <= running.priority;
        });
        m.waiting.insert(pos, preempted);
        runTask(task, false);
        return;
    }
    t.phase = Phase::Queued;
    auto pos = std::find_if(m.waiting.begin(), m.waiting.end(),
                            [&](int w) { return m_activities[size_t(w)].priority < t.priority; });
    m.waiting.insert(pos, task);
    notifyTask(TaskState::Queued, task);
}

void Player::handOver(int manager)
{
    react([this, manager] {
        Manager &m = m_managers[size_t(manager)];
        if (m.running >= 0 || m.waiting.empty()) return;
        const int next = m.waiting.front();
        m.waiting.erase(m.waiting.begin());
        runTask(next, m_activities[size_t(next)].preempted);
    });
}

void Player::runTask(int task, bool resumed)
{
    Activity &t = m_activities[size_t(task)];
    Manager &m = m_managers[size_t(t.manager)];
    m.running = task;
    t.phase = Phase::Running;
    notifyTask(resumed ? (t.restart ? TaskState::Restarted : TaskState::Resumed)
                       : TaskState::Running,
               task);
    if (!resumed || t.restart) t.cursor = 0;
    t.preempted = false;
    if (!resumed) fireEvent(t.element, 0, -1, false);
    startChildren(task);
}

// ---- containers ---------------------------------------------------------------------------

void Player::startActivity(int a)
{
    Activity &act = m_activities[size_t(a)];
    act.phase = Phase::Running;
    act.cursor = 0;
    if (act.kind == ElementKind::Action) {
        startAction(a);
        return;
    }
    fireEvent(act.element, 0, -1, false);
    startChildren(a);
}

void Player::startChildren(int a)
{
    Activity &act = m_activities[size_t(a)];
    if (act.phase != Phase::Running) return;
    switch (act.kind) {
    case ElementKind::Task:
    case ElementKind::Sequential: {
        // Children that end as they start (instant actions, empty containers) move the
        // cursor on from this loop, not from a nested call: a long run of them needs no
        // deep stack.
        if (act.advancing) {
            act.again = true;
            return;
        }
        act.advancing = true;
        do {
            act.again = false;
            if (act.cursor >= int(act.children.size())) {
                act.advancing = false;
                endActivity(a, false);
                return;
            }
            const int child = act.children[size_t(act.cursor)];
            Activity &c = m_activities[size_t(child)];
            if (c.hasStartOn)
                c.phase = Phase::Waiting;
            else
                startActivity(child);
        } while (act.again && act.phase == Phase::Running);
        act.advancing = false;
        return;
    }
    case ElementKind::Parallel: {
        for (int child : act.children) {
            Activity &c = m_activities[size_t(child)];
            c.phase = c.hasStartOn ? Phase::Waiting : Phase::Idle;
        }
        // A child that ends at once must not end the parallel before its siblings start.
        act.starting = true;
        for (int child : act.children)
            if (m_activities[size_t(child)].phase == Phase::Idle && act.phase == Phase::Running)
                startActivity(child);
        act.starting = false;
        if (act.phase == Phase::Running) childEnded(a, -1); // ends at once when nothing runs
        return;
    }
    case ElementKind::Selected: {
        int chosen = -1;
        for (int child : act.children)
            if (m_activities[size_t(child)].condition &&
                m_activities[size_t(child)].condition->holds(*m_states)) {
                chosen = child;
                break;
            }
        if (chosen < 0) {
            double total = 0;
            for (int child : act.children)
                if (!m_activities[size_t(child)].condition)
                    total += std::max(0.0, m_activities[size_t(child)].weight);
            // A uniform draw in [0, total) that does not depend on the standard library.
            const double draw = double(m_random() >> 8) / double(1u << 24) * total;
            double sum = 0;
            for (int child : act.children) {
                const Activity &c = m_activities[size_t(child)];
                if (c.condition || c.weight <= 0) continue;
                sum += c.weight;
                if (draw < sum) {
                    chosen = child;
                    break;
                }
            }
        }
        if (chosen < 0) {
            endActivity(a, false);
            return;
        }
        act.cursor =
            int(std::find(act.children.begin(), act.children.end(), chosen) - act.children.begin());
        startActivity(chosen);
        return;
    }
    default:
        endActivity(a, false);
    }
}

void Player::childEnded(int parent, int child)
{
    Activity &p = m_activities[size_t(parent)];
    if (p.phase != Phase::Running) return;
    switch (p.kind) {
    case ElementKind::Task:
    case ElementKind::Sequential:
        if (child >= 0 && p.cursor < int(p.children.size()) &&
            p.children[size_t(p.cursor)] == child) {
            ++p.cursor;
            startChildren(parent); // from the loop that started the child, if it still runs
        }
        return;
    case ElementKind::Parallel: {
        if (p.starting) return;
        bool running = false;
        for (int c : p.children)
            running = running || m_activities[size_t(c)].phase == Phase::Running ||
                      m_activities[size_t(c)].phase == Phase::Queued;
        if (running) return;
        // Children still waiting for an event are cancelled with the parallel.
        for (int c : p.children)
            if (m_activities[size_t(c)].phase == Phase::Waiting)
                m_activities[size_t(c)].phase = Phase::Idle;
        endActivity(parent, false);
        return;
    }
    case ElementKind::Selected:
        endActivity(parent, false);
        return;
    default:
        return;
    }
}

void Player::endActivity(int a, bool stopped)
{
    Activity &act = m_activities[size_t(a)];
    if (act.phase == Phase::Done || act.phase == Phase::Idle) return;
    act.phase = Phase::Done;
    if (act.kind == ElementKind::Task) {
        Manager &m = m_managers[size_t(act.manager)];
        notifyTask(stopped ? TaskState::Stopped : TaskState::Ended, a);
        if (m.running == a) m.running = -1;
        m.waiting.erase(std::remove(m.waiting.begin(), m.waiting.end(), a), m.waiting.end());
        if (!stopped) fireEvent(act.element, 1, -1, false);
        // The next task runs from the reaction queue, so that tasks handing over to each
        // other in one instant do not nest.
        handOver(act.manager);
        return;
    }
    if (!stopped) fireEvent(act.element, 1, -1, false);
    if (act.parent >= 0) childEnded(act.parent, a);
}

void Player::stopActivity(int a)
{
    Activity &act = m_activities[size_t(a)];
    if (act.phase == Phase::Waiting || act.phase == Phase::Idle) {
        act.phase = Phase::Idle;
        return;
    }
    if (act.kind == ElementKind::Action) {
        finishAction(a, true);
        return;
    }
    if (act.kind == ElementKind::Task && act.phase == Phase::Queued) {
        Manager &m = m_managers[size_t(act.manager)];
        m.waiting.erase(std::remove(m.waiting.begin(), m.waiting.end(), a), m.waiting.end());
        act.phase = Phase::Running; // so that endActivity reports the stop
    }
    const Phase before = act.phase;
    act.phase = Phase::Idle; // children must not advance the container while it stops
    // What waits on a channel goes first: stopping a running action must not begin the
    // next one of the same container on that channel.
    withdrawQueued(a);
    for (int c : act.children)
        stopActivity(c);
    act.phase = before;
    endActivity(a, true);
}

void Player::withdrawQueued(int a)
{
    for (int c : m_activities[size_t(a)].children) {
        const Activity &child = m_activities[size_t(c)];
        if (child.kind != ElementKind::Action)
            withdrawQueued(c);
        else if (child.phase == Phase::Queued)
            finishAction(c, true); // leaves the channel's queue, ends nothing
    }
}

// ---- actions ------------------------------------------------------------------------------

} // namespace mpml3d::player
