// The player's side of what commands do: the ActionHost their start hooks (in the registry)
// call, the channels actions queue on, and how an action ends.
#include "player_p.h"

#include <cmath>

namespace mpml3d::player {

using namespace detail;
using lang::ElementKind;

/// What a command's start hook asks of the player (lang::ActionHost), for one action.
class Player::Host final : public lang::ActionHost
{
public:
    Host(Player &player, int action, quint64 run)
        : p(player), a(action), generation(run),
          entity(player.m_activities[size_t(action)].command->entity.toString())
    {
    }

    void endAfter(double seconds) override { endAt(p.m_time + seconds); }
    void end() override { p.finishAction(a, false); }

    void speak(QStringView said) override
    {
        Activity &act = p.m_activities[size_t(a)];
        const QString text = said.toString();
        act.utterance =
            speech::synthesize(text, p.m_voices.value(entity), p.prosodyOf(*act.command));
        if (!act.utterance.ok()) {
            DiagnosticEvent d;
            d.time = p.m_time;
            d.kind = DiagnosticEvent::Kind::Speech;
            d.message = act.utterance.error;
            d.line = int(p.m_doc->range(p.m_doc->element(act.element).startTag).start.line);
            d.activity = act.element;
            p.notify(&PlayerObserver::diagnostic, d);
        }
        p.notify(&PlayerObserver::speechStarted, SpeechEvent{p.m_time, p.ref(a), &act.utterance});
        p.setState(slot(QStringLiteral("speaking")), StateValue::fromBool(true));
        p.speakWith(entity, &act.utterance);
        const double t0 = p.m_time;
        for (qsizetype i = 0; i < act.utterance.words.size(); ++i) {
            const speech::WordTiming w = act.utterance.words[i];
            // saysWord holds the word without the punctuation around it ("ken?" -> "ken").
            qsizetype wb = w.textBegin, we = w.textEnd;
            while (wb < we && !text[wb].isLetterOrNumber())
                ++wb;
            while (we > wb && !text[we - 1].isLetterOrNumber())
                --we;
            const QString word = text.mid(wb, we - wb);
            Player *player = &p;
            const int action = a;
            const quint64 gen = generation;
            const QString who = entity;
            p.schedule(t0 + w.begin, [player, action, gen, i, word, who] {
                Activity &x = player->m_activities[size_t(action)];
                if (x.generation != gen || x.phase != Phase::Running) return;
                player->notify(&PlayerObserver::speechWord,
                               WordEvent{player->m_time, x.element, who, int(i), word});
                player->subaction(action, false, int(i), true, word);
                player->setState(player->m_states->slot(who, QStringLiteral("saysWord")),
                                 StateValue::fromText(word), true);
                player->fireEvent(x.element, 0, int(i), false);
            });
            p.schedule(t0 + w.end, [player, action, gen, i, word, who] {
                Activity &x = player->m_activities[size_t(action)];
                if (x.generation != gen || x.phase != Phase::Running) return;
                player->subaction(action, true, int(i), true, word);
                player->setState(player->m_states->slot(who, QStringLiteral("saysWord")),
                                 StateValue::fromText(QString()));
                player->fireEvent(x.element, 1, int(i), false);
            });
        }
        endAt(t0 + act.utterance.duration);
    }

    void gesture() override
    {
        const script::Command &c = *p.m_activities[size_t(a)].command;
        const bool posture = p.m_activities[size_t(a)].spec->behaviour.holds;
        auto named = [&](QStringView n) -> const script::Value * {
            for (const script::Argument &arg : c.args)
                if (arg.name == n) return &arg.value;
            return nullptr;
        };
        const script::Value *first = positional(0);
        const QString name = first ? first->text.toString() : QString();
        const bool repeat = named(u"repeat") && named(u"repeat")->boolean;
        GestureEvent g;
        g.time = p.m_time;
        g.entity = entity;
        g.gesture = name;
        g.action = p.m_activities[size_t(a)].element;
        for (const script::Argument &arg : c.args)
            if (!arg.name.isEmpty() && arg.value.kind == script::Value::Kind::Number)
                g.adverbs.push_back({arg.name.toString(), arg.value.number, {}});
        // Adverbs bound to state parameters take the parameter's value now, unless the
        // command gives them.
        for (int i : p.m_doc->elementsNamed(QStringLiteral("AdverbBinding"))) {
            const Element &binding = p.m_doc->element(i);
            const Element &owner = p.m_doc->element(binding.parent);
            if (owner.attributeValue(QStringLiteral("name")) != entity ||
                binding.attributeValue(QStringLiteral("gesture")) != name)
                continue;
            const QString adverb = binding.attributeValue(QStringLiteral("adverb"));
            if (named(adverb)) continue;
            const QString parameter = binding.attributeValue(QStringLiteral("parameter"));
            const int s = slot(parameter);
            if (s >= 0) g.adverbs.push_back({adverb, p.m_states->value(s).number, {parameter}});
        }
        p.notify(&PlayerObserver::gesture, g);
        p.setState(slot(QStringLiteral("gesture")), StateValue::fromText(name));
        if (posture) {
            endAt(p.m_time + kPostureDuration);
            return;
        }
        const double t0 = p.m_time;
        Player *player = &p;
        const int action = a;
        const quint64 gen = generation;
        for (int k = 0; k < 3; ++k) {
            const PhaseSpan ph = kGesturePhases[k];
            for (int edge = 0; edge < 2; ++edge)
                p.schedule(t0 + (edge ? ph.end : ph.begin), [player, action, gen, k, edge] {
                    Activity &x = player->m_activities[size_t(action)];
                    if (x.generation != gen || x.phase != Phase::Running) return;
                    player->subaction(action, edge != 0, k, false,
                                      QString::fromUtf16(kGesturePhases[k].name));
                    player->fireEvent(x.element, edge, k, false);
                });
        }
        if (!repeat) endAt(t0 + kGestureDuration);
    }

    void look(QStringView target) override
    {
        const QString t = target.toString();
        p.setState(slot(QStringLiteral("gazeTarget")), StateValue::fromText(t));
        p.gazeAt(entity, t);
    }

    void stopGestures() override
    {
        if (p.m_bodyOf.contains(entity)) {
            // The body moves gracefully to its next queued gesture or to rest; the
            // gesture's action ends when the engine says the gesture has ended.
            p.stopGestures(p.m_bodyOf.value(entity));
            return;
        }
        // Interrupts the gesture that runs; queued gestures follow as usual.
        const script::Command &c = *p.m_activities[size_t(a)].command;
        for (size_t i = 0; i < p.m_activities.size(); ++i) {
            const Activity &g = p.m_activities[i];
            if (g.command && g.command->entity == c.entity && g.channel >= 0 &&
                p.m_channels[size_t(g.channel)].current == int(i) && g.phase == Phase::Running &&
                channelOf(g.spec) == ChannelKind::Gesture)
                p.finishAction(int(i), true);
        }
    }

    void setState(const script::Value *name, const script::Value *value, double seconds) override
    {
        const int s = name ? slot(name->text.toString()) : -1;
        if (s < 0 || !value) {
            p.finishAction(a, false);
            return;
        }
        // A later change of the state overrides a ramp still running on it.
        std::vector<int> overridden;
        for (const Ramp &r : p.m_ramps)
            if (r.slot == s && r.action != a) overridden.push_back(r.action);
        for (int o : overridden)
            p.finishAction(o, true);
        if (seconds > 0 && p.m_states->value(s).isNumber()) {
            const double from = p.m_states->value(s).number, to = value->number;
            p.m_ramps.push_back({s, from, to, p.m_time, p.m_time + seconds, a});
            Player *player = &p;
            const int action = a;
            const quint64 gen = generation;
            p.schedule(p.m_time + seconds, [player, action, gen, s, to] {
                if (player->m_activities[size_t(action)].generation != gen)
                    return; // overridden or stopped
                player->m_ramps.erase(
                    std::remove_if(player->m_ramps.begin(), player->m_ramps.end(),
                                   [&](const Ramp &r) { return r.action == action; }),
                    player->m_ramps.end());
                player->setState(s, StateValue::fromNumber(to));
                if (player->m_activities[size_t(action)].phase == Phase::Running)
                    player->finishAction(action, false);
            });
        } else {
            p.setState(s, valueOf(*value));
            p.finishAction(a, false);
        }
    }

    void changeTask() override
    {
        const bool start =
            p.m_activities[size_t(a)].spec->behaviour.task == lang::TaskChange::Start;
        // The action ends, then the task starts (or stops), from the reaction queue once
        // the call chain that began the action has returned: tasks that start each other,
        // or themselves, in no time take turns there instead of nesting (the runaway guard
        // ends such a loop), and consecutive actions take effect in their order.
        Player *player = &p;
        const int action = a;
        const quint64 gen = generation;
        const int task = p.m_activities[size_t(a)].task;
        p.later([player, action, gen, task, start] {
            const Activity &x = player->m_activities[size_t(action)];
            if (x.generation != gen || x.phase != Phase::Running) return; // stopped
            player->finishAction(action, false);
            if (task < 0) return;
            if (start)
                player->enqueueTask(task);
            else
                player->stopActivity(task);
        });
    }

private:
    const script::Value *positional(int i) const
    {
        int k = 0;
        for (const script::Argument &arg : p.m_activities[size_t(a)].command->args)
            if (arg.name.isEmpty() && k++ == i) return &arg.value;
        return nullptr;
    }
    int slot(const QString &state) const { return p.m_states->slot(entity, state); }
    void endAt(double t)
    {
        Player *player = &p;
        const int action = a;
        const quint64 gen = generation;
        p.schedule(t, [player, action, gen] {
            if (player->m_activities[size_t(action)].generation == gen &&
                player->m_activities[size_t(action)].phase == Phase::Running)
                player->finishAction(action, false);
        });
    }

    Player &p;
    const int a;
    const quint64 generation;
    const QString entity;
};

void Player::startAction(int a)
{
    Activity &act = m_activities[size_t(a)];
    if (const int b = bodyOfActivity(a); b >= 0) {
        startGesture(a, b); // the engine queues it
        return;
    }
    if (act.channel >= 0) {
        Channel &ch = m_channels[size_t(act.channel)];
        if (ch.current >= 0) {
            bool interrupt = false;
            for (const script::Argument &arg : act.command->args)
                interrupt = interrupt || (arg.name == u"interrupt" && arg.value.boolean);
            act.phase = Phase::Queued;
            if (interrupt) {
                // Next in line, and the running gesture ends now.
                ch.queue.insert(ch.queue.begin(), a);
                finishAction(ch.current, true);
            } else {
                ch.queue.push_back(a);
            }
            return;
        }
        ch.current = a;
    }
    beginAction(a);
}

void Player::beginAction(int a)
{
    Activity &act = m_activities[size_t(a)];
    act.phase = Phase::Running;
    act.beganAt = m_time;
    act.open.clear();
    const quint64 generation = ++act.generation;
    notify(&PlayerObserver::actionChanged, ActionEvent{m_time, ActionState::Began, ref(a)});
    fireEvent(act.element, 0, -1, false);
    if (act.phase != Phase::Running) return; // stopped by a link on its own begin
    if (act.spec && act.spec->behaviour.start) {
        Host host(*this, a, generation);
        act.spec->behaviour.start(host, *act.command);
    } else {
        finishAction(a, false);
    }
}

void Player::subaction(int a, bool end, int index, bool word, const QString &label)
{
    Activity &act = m_activities[size_t(a)];
    notify(&PlayerObserver::subaction,
           SubactionEvent{m_time, ref(a), !end, index, word, label, false});
    if (end)
        act.open.erase(
            std::remove_if(act.open.begin(), act.open.end(),
                           [index](const Activity::OpenSubaction &o) { return o.index == index; }),
            act.open.end());
    else
        act.open.push_back({index, word, label});
}

void Player::finishAction(int a, bool stopped)
{
    Activity &act = m_activities[size_t(a)];
    const bool engine = bodyOfActivity(a) >= 0;
    if (engine && act.phase == Phase::Queued) {
        cancelGesture(a); // still waiting on the body
        act.phase = Phase::Idle;
        return;
    }
    if (act.phase == Phase::Queued && act.channel >= 0) {
        Channel &ch = m_channels[size_t(act.channel)];
        ch.queue.erase(std::remove(ch.queue.begin(), ch.queue.end(), a), ch.queue.end());
        act.phase = Phase::Idle;
        return;
    }
    if (act.phase != Phase::Running) return;
    ++act.generation; // its timers are void now
    const script::Command &c = *act.command;
    const QString entity = c.entity.toString();
    // A word or phase cut off by the stop ends with it (its end links do not fire, as
    // those of a stopped action do not).
    if (stopped)
        for (const Activity::OpenSubaction &s : std::exchange(act.open, {}))
            notify(&PlayerObserver::subaction,
                   SubactionEvent{m_time, ref(a), false, s.index, s.word, s.label, true});
    act.open.clear();
    const ChannelKind channel = channelOf(act.spec);
    if (channel == ChannelKind::Speech) {
        speakWith(entity, nullptr);
        setState(m_states->slot(entity, QStringLiteral("saysWord")),
                 StateValue::fromText(QString()));
        setState(m_states->slot(entity, QStringLiteral("speaking")), StateValue::fromBool(false));
    } else if (engine) {
        // Stopped by the plot while the body performs it: the body moves on; its
        // gesture.end follows from the engine.
        if (act.gesture != 0) cancelGesture(a);
    } else if (channel == ChannelKind::Gesture) {
        GestureEvent g;
        g.time = m_time;
        g.begin = false;
        g.entity = entity;
        g.gesture = c.args.empty() ? QString() : c.args.front().value.text.toString();
        g.action = act.element;
        g.interrupted = stopped;
        notify(&PlayerObserver::gesture, g);
        if (!act.spec->behaviour.holds) // a posture's name stays: the body holds it
            setState(m_states->slot(entity, QStringLiteral("gesture")),
                     StateValue::fromText(QString()));
    } else if (act.spec && act.spec->behaviour.channel == lang::Channel::State) {
        m_ramps.erase(std::remove_if(m_ramps.begin(), m_ramps.end(),
                                     [&](const Ramp &r) { return r.action == a; }),
                      m_ramps.end());
    }
    notify(&PlayerObserver::actionChanged,
           ActionEvent{m_time, stopped ? ActionState::Stopped : ActionState::Ended, ref(a)});
    // The channel moves on.
    if (act.channel >= 0) {
        Channel &ch = m_channels[size_t(act.channel)];
        if (ch.current == a) {
            ch.current = -1;
            if (!ch.queue.empty()) {
                const int next = ch.queue.front();
                ch.queue.erase(ch.queue.begin());
                ch.current = next;
                beginAction(next);
            }
        }
    }
    act.phase = Phase::Running; // endActivity expects a running activity
    endActivity(a, stopped);
}

} // namespace mpml3d::player
