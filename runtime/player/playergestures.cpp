// Gestures on the animation engine: each human entity's body is a gesture channel of the
// engine; gesture and posture actions queue on it and follow its events.
#include "player_p.h"

#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "speech/visemes.h"

#include <QThreadPool>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace mpml3d::player {

using namespace detail;
using lang::ElementKind;

namespace {

/// Every morph target of the character's meshes, each name once, in mesh order.
std::vector<std::string> morphTargetNames(const formats::LoadedCharacter &loaded)
{
    std::vector<std::string> names;
    for (const anim::Mesh &mesh : loaded.model->meshes)
        for (const anim::MorphTarget &m : mesh.morphs)
            if (std::find(names.begin(), names.end(), m.name) == names.end())
                names.push_back(m.name);
    return names;
}

} // namespace

void Player::loadBodies()
{
    const ResourceLocator fallback;
    const ResourceLocator &resources = m_options.resources ? *m_options.resources : fallback;
    // Without a cache, bodies of one character share its load within this player.
    QHash<QString, std::shared_ptr<const formats::LoadedCharacter>> own;
    readScene();
    for (int i : m_doc->elementsNamed(QStringLiteral("Entity"))) {
        const Element &e = m_doc->element(i);
        if (e.attributeValue(QStringLiteral("type")) != u"human") continue;
        QString resourcePath = e.attributeValue(QStringLiteral("resourcePath"));
        for (int c : e.children)
            if (m_doc->element(c).is(ElementKind::Property) &&
                m_doc->element(c).attributeValue(QStringLiteral("name")) == u"resourcePath")
                resourcePath = m_doc->element(c).text.trimmed().toString();
        // Nothing outside the script's folder and the shipped characters is opened (check
        // refuses such a path): the entity then has no body.
        const QString folder = resources.findCharacterOrDefault(resourcePath, m_doc->fileName);
        if (folder.isEmpty()) continue;
        formats::FormatErrors errors;
        std::shared_ptr<const formats::LoadedCharacter> loaded;
        const quint64 generation = m_options.cache ? m_options.cache->generation() : 0;
        if (m_options.cache) {
            loaded = m_options.cache->character(folder, errors);
        } else if (own.contains(folder)) {
            loaded = own.value(folder);
        } else if (auto read = std::make_shared<formats::LoadedCharacter>();
                   formats::loadCharacter(folder, *read, errors)) {
            loaded = std::move(read);
            own.insert(folder, loaded);
        }
        if (!loaded) {
            // Observers are added after construction: start() reports these.
            for (const formats::FormatError &fe : errors) {
                TraceEvent d = event("diag");
                d.text(QStringLiteral("message"), fe.toString());
                m_buildDiagnostics.push_back(std::move(d));
            }
            continue;
        }
        Body b;
        b.entity = e.attributeValue(QStringLiteral("name"));
        b.loaded = loaded;
        b.folder = folder;
        b.generation = generation;
        b.channel = std::make_unique<anim::GestureChannel>(loaded->character);
        b.channel->setSettings(m_options.transitions);
        b.gaze = anim::GazeController(loaded->character->skeleton());
        b.morphNames = morphTargetNames(*loaded);
        b.morphWeights.assign(b.morphNames.size(), 0.0f);
        b.index = int(m_bodies.size());
        b.pose = loaded->character->restPose();
        b.expressionSlot = m_states->slot(b.entity, QStringLiteral("expression"));
        b.expression.assign(b.morphNames.size(), 0.0f);
        m_bodyOf.insert(b.entity, int(m_bodies.size()));
        m_bodies.push_back(std::move(b));
    }
}

void Player::refreshBodies()
{
    formats::ResourceCache *cache = m_options.cache;
    if (!cache) return;
    const quint64 generation = cache->generation();
    for (Body &b : m_bodies) {
        if (b.reload) {
            if (!b.reload->isReady()) continue; // the body plays on with what it has
            const std::shared_ptr<Reload> done = std::move(b.reload);
            takeUp(b, std::move(done->loaded), done->errors);
        }
        if (b.generation == generation) continue;
        b.generation = generation;
        if (m_options.reloadInBackground) {
            // The cache is thread-safe; the load hands over its result only when complete.
            auto reload = std::make_shared<Reload>();
            QThreadPool::globalInstance()->start([reload, cache, folder = b.folder] {
                formats::FormatErrors errors;
                auto loaded = cache->character(folder, errors);
                {
                    const std::lock_guard lock(reload->mutex);
                    reload->loaded = std::move(loaded);
                    reload->errors = std::move(errors);
                    reload->ready = true;
                }
                reload->done.notify_all();
            });
            b.reload = std::move(reload);
            continue;
        }
        formats::FormatErrors errors;
        auto loaded = cache->character(b.folder, errors);
        takeUp(b, std::move(loaded), errors);
    }
}

void Player::takeUp(Body &b, std::shared_ptr<const formats::LoadedCharacter> loaded,
                    const QList<formats::FormatError> &errors)
{
    if (!loaded) {
        for (const formats::FormatError &fe : errors) {
            DiagnosticEvent d;
            d.time = m_time;
            d.kind = DiagnosticEvent::Kind::Build;
            d.message = QStringLiteral("%1 keeps its character: %2").arg(b.entity, fe.toString());
            notify(&PlayerObserver::diagnostic, d);
        }
        return;
    }
    if (loaded == b.loaded || !b.channel->setCharacter(loaded->character)) return;
    b.retired.push_back(std::move(b.loaded));
    b.loaded = std::move(loaded);
    if (std::vector<std::string> names = morphTargetNames(*b.loaded); names != b.morphNames) {
        b.morphNames = std::move(names);
        b.morphWeights.assign(b.morphNames.size(), 0.0f);
        b.expression.assign(b.morphNames.size(), 0.0f);
    }
}

bool Player::reloading() const
{
    return std::any_of(m_bodies.begin(), m_bodies.end(),
                       [](const Body &b) { return b.reload != nullptr; });
}

void Player::waitForReloads()
{
    for (Body &b : m_bodies)
        if (b.reload) b.reload->wait();
}

QStringList Player::bodies() const
{
    QStringList names;
    for (const Body &b : m_bodies)
        names << b.entity;
    return names;
}

const anim::GestureChannel *Player::body(const QString &entity) const
{
    const int b = m_bodyOf.value(entity, -1);
    return b < 0 ? nullptr : m_bodies[size_t(b)].channel.get();
}

anim::GestureChannel *Player::body(const QString &entity)
{
    const int b = m_bodyOf.value(entity, -1);
    return b < 0 ? nullptr : m_bodies[size_t(b)].channel.get();
}

std::uint64_t Player::playGesture(const QString &entity, const anim::GestureRequest &request)
{
    const int b = m_bodyOf.value(entity, -1);
    if (b < 0) return 0;
    Body &body = m_bodies[size_t(b)];
    const auto &gestures = body.loaded->character->catalog().gestures;
    if (request.gesture < 0 || size_t(request.gesture) >= gestures.size()) return 0;
    OutsideInput note;
    note.kind = OutsideInput::Kind::Gesture;
    note.name = entity;
    note.gesture = request;
    noteOutside(std::move(note));
    const std::uint64_t id = body.channel->play(request);
    if (id)
        body.gestures.insert(
            id, {-1, QString::fromStdString(gestures[size_t(request.gesture)].name), request.hold});
    return id;
}

std::shared_ptr<const formats::LoadedCharacter> Player::character(const QString &entity) const
{
    const int b = m_bodyOf.value(entity, -1);
    return b < 0 ? nullptr : m_bodies[size_t(b)].loaded;
}

int Player::bodyOfActivity(int a) const
{
    const Activity &act = m_activities[size_t(a)];
    if (!act.command || channelOf(act.spec) != ChannelKind::Gesture) return -1;
    return m_bodyOf.value(act.command->entity.toString(), -1);
}

int Player::phaseIndex(int sourceActivity, QStringView phase) const
{
    const int b = bodyOfActivity(sourceActivity);
    if (b < 0) {
        for (int k = 0; k < 3; ++k)
            if (phase == QStringView(kGesturePhases[k].name)) return k;
        return -2;
    }
    const script::Command &c = *m_activities[size_t(sourceActivity)].command;
    const QString name = c.args.empty() ? QString() : c.args.front().value.text.toString();
    const anim::Character &ch = *m_bodies[size_t(b)].loaded->character;
    const int g = ch.findGesture(name.toStdString());
    if (g < 0) return -2;
    const auto &phases = ch.verb(g)->phases();
    for (size_t k = 0; k < phases.size(); ++k)
        if (phase == QString::fromStdString(phases[k].name)) return int(k);
    return -2; // no such phase: never fires (the validator reports it)
}

void Player::startGesture(int a, int b)
{
    Activity &act = m_activities[size_t(a)];
    Body &body = m_bodies[size_t(b)];
    const script::Command &c = *act.command;
    const QString written = c.args.empty() ? QString() : c.args.front().value.text.toString();
    const anim::Character &ch = *body.loaded->character;
    anim::GestureRequest r;
    r.gesture = ch.findGesture(written.toStdString());
    // Names resolve ignoring case; the trace and the entity's `gesture` state carry the
    // catalog's spelling.
    const QString name =
        r.gesture < 0 ? written : QString::fromStdString(ch.verb(r.gesture)->name());
    if (r.gesture < 0) {
        DiagnosticEvent d;
        d.time = m_time;
        d.kind = DiagnosticEvent::Kind::Gesture;
        d.message = QStringLiteral("%1 has no gesture '%2'").arg(body.entity, name);
        d.line = int(m_doc->range(m_doc->element(act.element).startTag).start.line);
        d.activity = act.element;
        notify(&PlayerObserver::diagnostic, d);
        beginGestureAction(a);
        finishAction(a, false);
        return;
    }
    const anim::GestureDefinition &def = ch.verb(r.gesture)->definition();
    for (const anim::AdverbDimension &d : def.adverbs)
        r.adverbs.push_back(d.defaultValue);
    auto dimension = [&def](QStringView adverb) {
        for (size_t d = 0; d < def.adverbs.size(); ++d)
            if (adverb == QString::fromStdString(def.adverbs[d].name)) return int(d);
        return -1;
    };
    // Adverbs bound to state parameters take the parameter's value; the command's own
    // named arguments win.
    std::vector<Body::Binding> bindings;
    for (int i : m_doc->elementsNamed(QStringLiteral("AdverbBinding"))) {
        const Element &binding = m_doc->element(i);
        const Element &owner = m_doc->element(binding.parent);
        if (owner.attributeValue(QStringLiteral("name")) != body.entity ||
            ch.findGesture(binding.attributeValue(QStringLiteral("gesture")).toStdString()) !=
                r.gesture)
            continue;
        const int d = dimension(binding.attributeValue(QStringLiteral("adverb")));
        const int slot =
            m_states->slot(body.entity, binding.attributeValue(QStringLiteral("parameter")));
        if (d < 0 || slot < 0) continue;
        if (m_states->value(slot).isNumber())
            r.adverbs[size_t(d)] = float(m_states->value(slot).number);
        bindings.push_back({slot, 0, d});
    }
    for (const script::Argument &arg : c.args) {
        if (arg.name.isEmpty()) continue;
        if (arg.name == u"interrupt") {
            r.interrupt = arg.value.boolean;
        } else if (arg.name == u"repeat") {
            r.repeat = arg.value.boolean;
        } else if (arg.name == u"variant") {
            r.variant = anim::parseVariant(arg.value.text.toString().toStdString());
        } else if (const int d = dimension(arg.name);
                   d >= 0 && arg.value.kind == script::Value::Kind::Number) {
            r.adverbs[size_t(d)] = float(arg.value.number);
            bindings.erase(std::remove_if(bindings.begin(), bindings.end(),
                                          [d](const Body::Binding &x) { return x.dimension == d; }),
                           bindings.end());
        }
    }
    r.hold = act.spec->behaviour.holds;
    const std::uint64_t id = body.channel->play(r);
    act.gesture = id;
    act.phase = Phase::Queued;
    body.gestures.insert(id, {a, name, r.hold});
    for (Body::Binding &x : bindings) {
        x.id = id;
        body.bindings.push_back(x);
    }
    settle(b);
}

void Player::beginGestureAction(int a)
{
    Activity &act = m_activities[size_t(a)];
    act.phase = Phase::Running;
    act.beganAt = m_time;
    act.open.clear();
    ++act.generation; // its earlier timers are void
    notify(&PlayerObserver::actionChanged, ActionEvent{m_time, ActionState::Began, ref(a)});
}

void Player::cancelGesture(int a)
{
    Activity &act = m_activities[size_t(a)];
    const int b = bodyOfActivity(a);
    if (b < 0 || act.gesture == 0) return;
    m_bodies[size_t(b)].channel->cancel(act.gesture);
    act.gesture = 0;
}

void Player::stopGestures(int b)
{
    m_bodies[size_t(b)].channel->stop();
}

void Player::settle(int b)
{
    // Lets the channel act on a request at once (start from rest, cut in), then reports.
    std::vector<anim::ChannelEvent> events;
    m_bodies[size_t(b)].channel->update(0, &events);
    for (const anim::ChannelEvent &e : events)
        bodyEvent(b, e);
}

void Player::updateBodies(double dt)
{
    refreshBodies();
    for (size_t b = 0; b < m_bodies.size(); ++b) {
        std::vector<anim::ChannelEvent> events;
        Body &body = m_bodies[b];
        body.channel->update(float(dt), &events);
        body.pose = body.channel->pose();
        body.gaze.update(float(dt), body.loaded->character->skeleton(),
                         entityTransform(body.entity), body.pose,
                         &body.loaded->character->limits());
        anim::visemeWeights(body.speech, float(m_time - body.speechStart), body.morphWeights);
        // Blinks in a rhythm of their own per body, so that two agents do not blink as one.
        const float blink =
            anim::blinkWeight(m_time, 3.7 + 0.6 * body.index, 1.1 + 0.9 * body.index);
        // The expression state: its morph target fades in, the others out (0.15 s).
        const std::string expression = body.expressionSlot >= 0
                                           ? m_states->value(body.expressionSlot).text.toStdString()
                                           : std::string();
        const std::string_view wanted = anim::expressionMorph(expression);
        const float follow = 1.0f - std::exp(-float(dt) / 0.15f);
        for (size_t k = 0; k < body.morphNames.size(); ++k) {
            if (body.morphNames[k] == "blink_L" || body.morphNames[k] == "blink_R")
                body.morphWeights[k] = blink;
            const float goal = body.morphNames[k] == wanted ? 1.0f : 0.0f;
            body.expression[k] += (goal - body.expression[k]) * follow;
            if (body.expression[k] > 1e-3f)
                body.morphWeights[k] = std::min(1.0f, body.morphWeights[k] + body.expression[k]);
        }
        for (const anim::ChannelEvent &e : events)
            bodyEvent(int(b), e);
        Body &after = m_bodies[b];
        if (!after.retired.empty() && after.channel->state() == anim::GestureChannel::State::Rest &&
            after.channel->queued().empty())
            after.retired.clear();
    }
}

const anim::Pose *Player::bodyPose(const QString &entity) const
{
    const int b = m_bodyOf.value(entity, -1);
    return b < 0 ? nullptr : &m_bodies[size_t(b)].pose;
}

std::vector<std::pair<std::string, float>> Player::bodyMorphs(const QString &entity) const
{
    std::vector<std::pair<std::string, float>> out;
    const int b = m_bodyOf.value(entity, -1);
    if (b < 0) return out;
    const Body &body = m_bodies[size_t(b)];
    for (size_t k = 0; k < body.morphNames.size(); ++k)
        if (body.morphWeights[k] > 0) out.emplace_back(body.morphNames[k], body.morphWeights[k]);
    return out;
}

void Player::speakWith(const QString &entity, const speech::Utterance *utterance)
{
    const int b = m_bodyOf.value(entity, -1);
    if (b < 0) return;
    Body &body = m_bodies[size_t(b)];
    body.speech.clear();
    body.speechStart = m_time;
    if (!utterance) return;
    for (const speech::PhonemeTiming &ph : utterance->phonemes) {
        const speech::Viseme v = speech::visemeOf(ph.name);
        const auto it =
            std::find(body.morphNames.begin(), body.morphNames.end(), v.target.toStdString());
        if (it == body.morphNames.end() || v.strength <= 0) continue;
        body.speech.push_back(
            {int(it - body.morphNames.begin()), float(ph.begin), float(ph.end), v.strength});
    }
}

void Player::gazeAt(const QString &entity, const QString &target)
{
    const int b = m_bodyOf.value(entity, -1);
    if (b < 0) return;
    Body &body = m_bodies[size_t(b)];
    if (target.isEmpty()) {
        body.gaze.setTarget(std::nullopt);
        return;
    }
    // The user sits where the viewport's camera is.
    glm::vec3 point = m_camera.position;
    if (target != u"camera") {
        point = entityPosition(target);
        // Look a person in the eyes, an object at its centre.
        point.y += m_bodyOf.contains(target) ? 1.6f : 0.0f;
    }
    body.gaze.setTarget(point);
}

void Player::bindingsChanged(int slot)
{
    for (Body &body : m_bodies)
        for (const Body::Binding &x : body.bindings)
            if (x.slot == slot && m_states->value(slot).isNumber())
                body.channel->setAdverb(x.id, x.dimension, float(m_states->value(slot).number));
}

void Player::bodyEvent(int b, const anim::ChannelEvent &e)
{
    Body &body = m_bodies[size_t(b)];
    const auto it = body.gestures.constFind(e.id);
    const Body::Gesture g = it != body.gestures.constEnd() ? *it : Body::Gesture{};
    // The activity, if it still waits for or performs this gesture.
    const int a =
        g.activity >= 0 && m_activities[size_t(g.activity)].gesture == e.id ? g.activity : -1;
    const anim::Character &ch = *body.loaded->character;
    auto phaseName = [&](int phase) {
        // The gesture's own verb: one started before its catalog was reloaded keeps it.
        const anim::GestureState *s = body.channel->gestureState(e.id);
        const int gi = ch.findGesture(g.name.toStdString());
        const anim::Verb *verb = s ? &s->verb() : gi < 0 ? nullptr : ch.verb(gi).get();
        if (!verb || phase < 0 || phase >= int(verb->phases().size())) return QString();
        return QString::fromStdString(verb->phases()[size_t(phase)].name);
    };
    switch (e.type) {
    case anim::ChannelEvent::GestureBegan: {
        GestureEvent t;
        t.entity = body.entity;
        t.gesture = g.name;
        t.action = g.activity >= 0 ? m_activities[size_t(g.activity)].element : -1;
        t.id = e.id;
        if (const anim::GestureState *s = body.channel->gestureState(e.id)) {
            const auto &dims = s->verb().definition().adverbs;
            for (size_t d = 0; d < dims.size(); ++d) {
                GestureEvent::Adverb adverb{QString::fromStdString(dims[d].name),
                                            std::round(double(s->adverbs()[d]) * 1e6) / 1e6,
                                            {}};
                for (const Body::Binding &x : body.bindings)
                    if (x.id == e.id && x.dimension == int(d))
                        adverb.boundTo << m_states->at(x.slot).state;
                t.adverbs.push_back(std::move(adverb));
            }
        }
        if (a >= 0) beginGestureAction(a);
        t.time = m_time;
        notify(&PlayerObserver::gesture, t);
        setState(m_states->slot(body.entity, QStringLiteral("gesture")),
                 StateValue::fromText(g.name));
        if (a >= 0) fireEvent(m_activities[size_t(a)].element, 0, -1, false);
        break;
    }
    case anim::ChannelEvent::PhaseBegan:
    case anim::ChannelEvent::PhaseEnded: {
        if (a < 0 || m_activities[size_t(a)].phase != Phase::Running) break;
        const bool end = e.type == anim::ChannelEvent::PhaseEnded;
        subaction(a, end, e.phase, false, phaseName(e.phase));
        fireEvent(m_activities[size_t(a)].element, end ? 1 : 0, e.phase, false);
        // A posture is taken once its performing phase begins; the body holds it on.
        if (!end && g.posture && a >= 0 && m_activities[size_t(a)].phase == Phase::Running) {
            const anim::GestureState *s = body.channel->gestureState(e.id);
            const int gi = ch.findGesture(g.name.toStdString());
            const anim::Verb *verb = s ? &s->verb() : gi < 0 ? nullptr : ch.verb(gi).get();
            static const std::vector<anim::Phase> none;
            const auto &phases = verb ? verb->phases() : none;
            int firstPerforming = -1;
            for (size_t k = 0; k < phases.size() && firstPerforming < 0; ++k)
                if (phases[k].performing) firstPerforming = int(k);
            if (e.phase == firstPerforming) {
                m_activities[size_t(a)].gesture = 0; // the body keeps it, the action is done
                finishAction(a, false);
            }
        }
        break;
    }
    case anim::ChannelEvent::GestureEnded: {
        GestureEvent t;
        t.time = m_time;
        t.begin = false;
        t.entity = body.entity;
        t.gesture = g.name;
        t.action = g.activity >= 0 ? m_activities[size_t(g.activity)].element : -1;
        t.id = e.id;
        t.interrupted = e.interrupted;
        notify(&PlayerObserver::gesture, t);
        const int slot = m_states->slot(body.entity, QStringLiteral("gesture"));
        if (slot >= 0 && m_states->value(slot).text == g.name)
            setState(slot, StateValue::fromText(QString()));
        // The record stays: the transition away from it still names it.
        body.bindings.erase(std::remove_if(body.bindings.begin(), body.bindings.end(),
                                           [&e](const Body::Binding &x) { return x.id == e.id; }),
                            body.bindings.end());
        if (a >= 0) {
            m_activities[size_t(a)].gesture = 0;
            if (m_activities[size_t(a)].phase == Phase::Running) finishAction(a, e.interrupted);
        }
        break;
    }
    case anim::ChannelEvent::TransitionBegan: {
        TransitionEvent t;
        t.time = m_time;
        const auto from = body.gestures.constFind(e.id), to = body.gestures.constFind(e.target);
        t.entity = body.entity;
        t.from = from != body.gestures.constEnd() ? from->name : QStringLiteral("rest");
        t.to = to != body.gestures.constEnd() ? to->name : QStringLiteral("rest");
        t.fromId = e.id;
        t.toId = e.target;
        t.variant = e.variant;
        t.duration = double(e.duration);
        // The channel's running transition, if it is still this one.
        if (body.channel->transition() && body.channel->current() == e.target) {
            t.transition = body.channel->transition();
            t.elapsed = double(body.channel->transitionTime());
        }
        notify(&PlayerObserver::transition, t);
        break;
    }
    case anim::ChannelEvent::InterruptDeferred: {
        notify(&PlayerObserver::deferred,
               DeferredEvent{m_time, body.entity, g.name, phaseName(e.phase),
                             g.activity >= 0 ? m_activities[size_t(g.activity)].element : -1});
        break;
    }
    case anim::ChannelEvent::TransitionEnded:
    case anim::ChannelEvent::Repeated:
        break;
    }
}

} // namespace mpml3d::player
