// The concrete actions of the player: what each command does on its entity's channel.
#include "player_p.h"

#include <cmath>

namespace mpml3d::player {

using namespace detail;
using lang::ElementKind;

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
    TraceEvent b = event("action.begin");
    describe(b, a);
    publish(b);
    fireEvent(act.element, 0, -1, false);
    if (act.phase != Phase::Running) return; // stopped by a link on its own begin
    const script::Command &c = *act.command;
    const QString entity = c.entity.toString();
    const QString command = c.name.toString();
    auto positional = [&](int i) -> const script::Value * {
        int k = 0;
        for (const script::Argument &arg : c.args)
            if (arg.name.isEmpty() && k++ == i) return &arg.value;
        return nullptr;
    };
    auto named = [&](QStringView n) -> const script::Value * {
        for (const script::Argument &arg : c.args)
            if (arg.name == n) return &arg.value;
        return nullptr;
    };
    auto endAt = [&](double t) {
        schedule(t, [this, a, generation] {
            if (m_activities[size_t(a)].generation == generation &&
                m_activities[size_t(a)].phase == Phase::Running)
                finishAction(a, false);
        });
    };
    auto slot = [&](const QString &state) { return m_states->slot(entity, state); };

    if (command == u"speak") {
        const QString text = positional(0) ? positional(0)->text.toString() : QString();
        act.utterance = speech::synthesize(text, m_voices.value(entity));
        if (!act.utterance.ok()) {
            TraceEvent d = event("diag");
            d.text(QStringLiteral("message"), act.utterance.error);
            d.number(QStringLiteral("line"),
                     m_doc->range(m_doc->element(act.element).startTag).start.line);
            publish(d);
        }
        setState(slot(QStringLiteral("speaking")), StateValue::fromBool(true));
        speakWith(entity, &act.utterance);
        const double t0 = m_time;
        for (qsizetype i = 0; i < act.utterance.words.size(); ++i) {
            const speech::WordTiming w = act.utterance.words[i];
            // saysWord holds the word without the punctuation around it ("ken?" -> "ken").
            qsizetype wb = w.textBegin, we = w.textEnd;
            while (wb < we && !text[wb].isLetterOrNumber())
                ++wb;
            while (we > wb && !text[we - 1].isLetterOrNumber())
                --we;
            const QString word = text.mid(wb, we - wb);
            schedule(t0 + w.begin, [this, a, generation, i, word, entity] {
                Activity &x = m_activities[size_t(a)];
                if (x.generation != generation || x.phase != Phase::Running) return;
                TraceEvent s = event("speech.word");
                s.text(QStringLiteral("entity"), entity)
                    .number(QStringLiteral("index"), double(i + 1))
                    .text(QStringLiteral("word"), word);
                publish(s);
                subaction(a, false, int(i), true, word);
                setState(m_states->slot(entity, QStringLiteral("saysWord")),
                         StateValue::fromText(word), true);
                fireEvent(x.element, 0, int(i), false);
            });
            schedule(t0 + w.end, [this, a, generation, i, word, entity] {
                Activity &x = m_activities[size_t(a)];
                if (x.generation != generation || x.phase != Phase::Running) return;
                subaction(a, true, int(i), true, word);
                setState(m_states->slot(entity, QStringLiteral("saysWord")),
                         StateValue::fromText(QString()));
                fireEvent(x.element, 1, int(i), false);
            });
        }
        endAt(t0 + act.utterance.duration);
    } else if (command == u"gesture" || command == u"posture") {
        const QString name = positional(0) ? positional(0)->text.toString() : QString();
        const bool repeat = named(u"repeat") && named(u"repeat")->boolean;
        TraceEvent g = event("gesture.begin");
        g.text(QStringLiteral("entity"), entity).text(QStringLiteral("gesture"), name);
        for (const script::Argument &arg : c.args)
            if (!arg.name.isEmpty() && arg.value.kind == script::Value::Kind::Number)
                g.number(arg.name.toString(), arg.value.number);
        // Adverbs bound to state parameters take the parameter's value now, unless the
        // command gives them.
        for (int i : m_doc->elementsNamed(QStringLiteral("AdverbBinding"))) {
            const Element &binding = m_doc->element(i);
            const Element &owner = m_doc->element(binding.parent);
            if (owner.attributeValue(QStringLiteral("name")) != entity ||
                binding.attributeValue(QStringLiteral("gesture")) != name)
                continue;
            const QString adverb = binding.attributeValue(QStringLiteral("adverb"));
            if (named(adverb)) continue;
            const QString parameter = binding.attributeValue(QStringLiteral("parameter"));
            const int p = slot(parameter);
            if (p >= 0)
                g.number(adverb, m_states->value(p).number)
                    .text(adverb + QStringLiteral("BoundTo"), parameter);
        }
        publish(g);
        setState(slot(QStringLiteral("gesture")), StateValue::fromText(name));
        if (command == u"posture") {
            endAt(m_time + kPostureDuration);
        } else {
            const double t0 = m_time;
            for (int k = 0; k < 3; ++k) {
                const PhaseSpan p = kGesturePhases[k];
                for (int edge = 0; edge < 2; ++edge)
                    schedule(t0 + (edge ? p.end : p.begin), [this, a, generation, k, edge] {
                        Activity &x = m_activities[size_t(a)];
                        if (x.generation != generation || x.phase != Phase::Running) return;
                        subaction(a, edge != 0, k, false,
                                  QString::fromUtf16(kGesturePhases[k].name));
                        fireEvent(x.element, edge, k, false);
                    });
            }
            if (!repeat) endAt(t0 + kGestureDuration);
        }
    } else if (command == u"gaze") {
        const QString target = positional(0) ? positional(0)->text.toString() : QString();
        setState(slot(QStringLiteral("gazeTarget")), StateValue::fromText(target));
        gazeAt(entity, target);
        endAt(m_time + kGazeDuration);
    } else if (command == u"stopGaze") {
        setState(slot(QStringLiteral("gazeTarget")), StateValue::fromText(QString()));
        gazeAt(entity, QString());
        finishAction(a, false);
    } else if (command == u"stopGesture" && m_bodyOf.contains(entity)) {
        // The body moves gracefully to its next queued gesture or to rest; the gesture's
        // action ends when the engine says the gesture has ended.
        stopGestures(m_bodyOf.value(entity));
        finishAction(a, false);
    } else if (command == u"stopGesture") {
        // Interrupts the gesture that runs; queued gestures follow as usual.
        for (size_t i = 0; i < m_activities.size(); ++i) {
            const Activity &g = m_activities[i];
            if (g.command && g.command->entity == c.entity && g.channel >= 0 &&
                m_channels[size_t(g.channel)].current == int(i) && g.phase == Phase::Running &&
                (g.command->name == u"gesture" || g.command->name == u"posture"))
                finishAction(int(i), true);
        }
        finishAction(a, false);
    } else if (command == u"write") {
        const QString text = positional(0) ? positional(0)->text.toString() : QString();
        const double seconds =
            positional(1) ? positional(1)->number : 1.5 + 0.05 * double(text.size());
        endAt(m_time + seconds);
    } else if (command == u"wait") {
        endAt(m_time + (positional(0) ? std::max(0.0, positional(0)->number) : 0.0));
    } else if (command == u"setStateParameter") {
        const int s = positional(0) ? slot(positional(0)->text.toString()) : -1;
        const double seconds = positional(2) ? positional(2)->number : 0;
        if (s < 0 || !positional(1)) {
            finishAction(a, false);
        } else {
            // A later change of the state overrides a ramp still running on it.
            std::vector<int> overridden;
            for (const Ramp &r : m_ramps)
                if (r.slot == s && r.action != a) overridden.push_back(r.action);
            for (int o : overridden)
                finishAction(o, true);
            if (seconds > 0 && m_states->value(s).isNumber()) {
                const double from = m_states->value(s).number, to = positional(1)->number;
                m_ramps.push_back({s, from, to, m_time, m_time + seconds, a});
                schedule(m_time + seconds, [this, a, generation, s, to] {
                    if (m_activities[size_t(a)].generation != generation)
                        return; // overridden or stopped
                    m_ramps.erase(std::remove_if(m_ramps.begin(), m_ramps.end(),
                                                 [&](const Ramp &r) { return r.action == a; }),
                                  m_ramps.end());
                    setState(s, StateValue::fromNumber(to));
                    if (m_activities[size_t(a)].phase == Phase::Running) finishAction(a, false);
                });
            } else {
                setState(s, valueOf(*positional(1)));
                finishAction(a, false);
            }
        }
    } else if (command == u"startTask" || command == u"stopTask") {
        // The action ends, then the task starts (or stops), from the reaction queue once
        // the call chain that began the action has returned: tasks that start each other,
        // or themselves, in no time take turns there instead of nesting (the runaway guard
        // ends such a loop), and consecutive actions take effect in their order.
        const int task = act.task;
        const bool start = command == u"startTask";
        later([this, a, generation, task, start] {
            const Activity &x = m_activities[size_t(a)];
            if (x.generation != generation || x.phase != Phase::Running) return; // stopped
            finishAction(a, false);
            if (task < 0) return;
            if (start)
                enqueueTask(task);
            else
                stopActivity(task);
        });
    } else {
        finishAction(a, false);
    }
}

void Player::subaction(int a, bool end, int index, bool word, const QString &label)
{
    Activity &act = m_activities[size_t(a)];
    TraceEvent s = event(end ? "subaction.end" : "subaction.begin");
    describe(s, a);
    s.number(QStringLiteral("index"), index + 1)
        .text(word ? QStringLiteral("word") : QStringLiteral("phase"), label);
    publish(s);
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
        for (const Activity::OpenSubaction &s : std::exchange(act.open, {})) {
            TraceEvent se = event("subaction.end");
            describe(se, a);
            se.number(QStringLiteral("index"), s.index + 1)
                .text(s.word ? QStringLiteral("word") : QStringLiteral("phase"), s.label)
                .field(QStringLiteral("stopped"), QStringLiteral("true"));
            publish(se);
        }
    act.open.clear();
    if (c.name == u"speak") {
        speakWith(entity, nullptr);
        setState(m_states->slot(entity, QStringLiteral("saysWord")),
                 StateValue::fromText(QString()));
        setState(m_states->slot(entity, QStringLiteral("speaking")), StateValue::fromBool(false));
    } else if (engine) {
        // Stopped by the plot while the body performs it: the body moves on; its
        // gesture.end follows from the engine.
        if (act.gesture != 0) cancelGesture(a);
    } else if (c.name == u"gesture" || c.name == u"posture") {
        TraceEvent g = event("gesture.end");
        g.text(QStringLiteral("entity"), entity)
            .text(QStringLiteral("gesture"),
                  c.args.empty() ? QString() : c.args.front().value.text.toString());
        if (stopped) g.field(QStringLiteral("interrupted"), QStringLiteral("true"));
        publish(g);
        if (c.name == u"gesture")
            setState(m_states->slot(entity, QStringLiteral("gesture")),
                     StateValue::fromText(QString()));
    } else if (c.name == u"setStateParameter") {
        m_ramps.erase(std::remove_if(m_ramps.begin(), m_ramps.end(),
                                     [&](const Ramp &r) { return r.action == a; }),
                      m_ramps.end());
    }
    TraceEvent e = event("action.end");
    describe(e, a);
    if (stopped) e.field(QStringLiteral("stopped"), QStringLiteral("true"));
    publish(e);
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
