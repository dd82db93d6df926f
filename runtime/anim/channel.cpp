#include "channel.h"

#include "quat.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

GestureChannel::GestureChannel(std::shared_ptr<const Character> character)
    : m_character(std::move(character))
{
    const Pose &rest = m_character->restPose();
    m_primary = m_pose = m_previous = m_scratch = m_target = m_sourcePose = m_secondaryPose = rest;
    bindSecondary();
}

bool GestureChannel::setCharacter(std::shared_ptr<const Character> character)
{
    if (!character) return false;
    const Skeleton &now = m_character->skeleton(), &next = character->skeleton();
    if (now.size() != next.size()) return false;
    for (int j = 0; j < now.size(); ++j)
        if (now[j].name != next[j].name || now[j].parent != next[j].parent) return false;
    m_character = std::move(character);
    bindSecondary();
    return true;
}

void GestureChannel::bindSecondary()
{
    m_secondaryJoints.clear();
    m_secondaryRestInverse.clear();
    m_secondaryCursor = {};
    const Pose &rest = m_character->restPose();
    if (const Clip *s = m_character->secondary()) {
        for (const RotationTrack &r : s->rotations)
            if (r.jointIndex >= 0) m_secondaryJoints.push_back(r.jointIndex);
        for (const TranslationTrack &r : s->translations)
            if (r.jointIndex >= 0) m_secondaryJoints.push_back(r.jointIndex);
        std::sort(m_secondaryJoints.begin(), m_secondaryJoints.end());
        m_secondaryJoints.erase(std::unique(m_secondaryJoints.begin(), m_secondaryJoints.end()),
                                m_secondaryJoints.end());
        for (int j : m_secondaryJoints)
            m_secondaryRestInverse.push_back(glm::conjugate(rest.rotations[size_t(j)]));
    }
}

std::uint64_t GestureChannel::play(GestureRequest request)
{
    if (request.gesture < 0 || request.gesture >= m_character->gestureCount()) return 0;
    Entry e;
    e.id = m_nextId++;
    e.state = GestureState(m_character->verb(request.gesture), m_character->restPose());
    e.state.setAdverbs(request.adverbs);
    e.open.assign(e.state.verb().phases().size(), 0);
    const bool interrupt = request.interrupt;
    e.request = std::move(request);
    const std::uint64_t id = e.id;
    if (interrupt) {
        m_queue.push_front(std::move(e));
        if (m_current) m_interrupt = true;
    } else {
        m_queue.push_back(std::move(e));
    }
    return id;
}

void GestureChannel::stop()
{
    if (m_current) m_interrupt = true;
}

bool GestureChannel::cancel(std::uint64_t id)
{
    for (auto it = m_queue.begin(); it != m_queue.end(); ++it)
        if (it->id == id) {
            m_queue.erase(it);
            return true;
        }
    if (m_current && m_current->id == id) {
        stop();
        return true;
    }
    return false;
}

bool GestureChannel::setAdverbs(std::uint64_t id, std::span<const float> adverbs)
{
    if (m_current && m_current->id == id) {
        m_current->state.setAdverbs(adverbs);
        if (m_state == State::Transition) m_current->retarget = true;
        return true;
    }
    for (Entry &e : m_queue)
        if (e.id == id) {
            e.state.setAdverbs(adverbs);
            return true;
        }
    return false;
}

bool GestureChannel::setAdverb(std::uint64_t id, int dimension, float value)
{
    const GestureState *s = gestureState(id);
    if (!s || dimension < 0 || dimension >= s->verb().dimensions()) return false;
    std::vector<float> a = s->adverbs();
    a[size_t(dimension)] = value;
    return setAdverbs(id, a);
}

const GestureState *GestureChannel::gestureState(std::uint64_t id) const
{
    if (m_current && m_current->id == id) return &m_current->state;
    for (const Entry &e : m_queue)
        if (e.id == id) return &e.state;
    return nullptr;
}

std::vector<std::uint64_t> GestureChannel::queued() const
{
    std::vector<std::uint64_t> ids;
    for (const Entry &e : m_queue)
        ids.push_back(e.id);
    return ids;
}

void GestureChannel::report(ChannelEvent::Type type, std::uint64_t id, int phase)
{
    if (!m_events) return;
    ChannelEvent e{type};
    e.time = m_time;
    e.id = id;
    e.phase = phase;
    m_events->push_back(e);
}

void GestureChannel::crossKey(Entry &e, int key, bool begin)
{
    const Verb &v = e.state.verb();
    const int n = int(v.phases().size());
    for (int p = 0; p < n; ++p)
        if (v.phaseEndKey(p) == key && e.open[size_t(p)]) {
            e.open[size_t(p)] = 0;
            report(ChannelEvent::PhaseEnded, e.id, p);
        }
    e.deferredBegin = begin ? -1 : key;
    if (!begin) return;
    for (int p = 0; p < n; ++p)
        if (v.phaseBeginKey(p) == key && !e.open[size_t(p)]) {
            report(ChannelEvent::PhaseBegan, e.id, p);
            if (v.phaseEndKey(p) == key) {
                report(ChannelEvent::PhaseEnded, e.id, p);
            } else {
                e.open[size_t(p)] = 1;
            }
        }
}

void GestureChannel::endPhases(Entry &e)
{
    for (size_t p = 0; p < e.open.size(); ++p)
        if (e.open[p]) {
            e.open[p] = 0;
            report(ChannelEvent::PhaseEnded, e.id, int(p));
        }
}

int GestureChannel::phaseAhead(const Entry &e) const
{
    const GestureState &s = e.state;
    if (s.fraction() >= 1 && s.segment() + 1 <= s.verb().keytimeCount() - 2)
        return s.verb().phaseOfSegment(s.segment() + 1);
    return s.phase();
}

int GestureChannel::handOverKey(const Entry &e) const
{
    const Verb &v = e.state.verb();
    const int lastKey = v.keytimeCount() - 1;
    const float pos = float(e.state.segment()) + e.state.fraction();
    int key = std::max(v.performEndKey(), std::min(lastKey, int(std::floor(pos))));
    while (key < lastKey) {
        const int p = v.phaseOfSegment(key);
        if (p < 0 || !(v.phases()[size_t(p)].vital || v.phases()[size_t(p)].vitalHold)) break;
        key = std::max(key + 1, v.phaseEndKey(p));
    }
    return std::min(key, lastKey);
}

std::optional<GestureChannel::Entry> GestureChannel::takeNext()
{
    if (m_queue.empty()) return std::nullopt;
    Entry e = std::move(m_queue.front());
    m_queue.pop_front();
    return e;
}

Configuration GestureChannel::currentConfiguration()
{
    const Pose &rest = m_character->restPose();
    switch (m_state) {
    case State::Rest:
        return {rest, PoseVelocity::zero(rest.size())};
    case State::Gesture:
        return m_current->state.configuration(true);
    case State::Transition:
        break;
    }
    Configuration c;
    c.velocity = PoseVelocity::zero(rest.size());
    if (!m_transition.targetPlays()) {
        constexpr float h = 1e-3f;
        c.pose = rest;
        m_transition.evaluate(m_transitionTime, c.pose);
        const float t0 = std::max(0.0f, m_transitionTime - h);
        if (m_transitionTime - t0 <= 0) {
            c.velocity = m_transition.start().velocity;
            return c;
        }
        m_transition.evaluate(t0, m_scratch);
        const float dt = m_transitionTime - t0;
        for (int j = 0; j < c.pose.size(); ++j) {
            const size_t i = size_t(j);
            c.velocity.angular[i] =
                angularVelocity(m_scratch.rotations[i], c.pose.rotations[i], dt);
            c.velocity.linear[i] = (c.pose.translations[i] - m_scratch.translations[i]) / dt;
        }
        return c;
    }
    // The baselines depend on motions that play on: the last frame's difference quotient.
    c.pose = m_primary;
    if (m_previousDt > 0)
        for (int j = 0; j < c.pose.size(); ++j) {
            const size_t i = size_t(j);
            c.velocity.angular[i] =
                angularVelocity(m_previous.rotations[i], m_primary.rotations[i], m_previousDt);
            c.velocity.linear[i] =
                (m_primary.translations[i] - m_previous.translations[i]) / m_previousDt;
        }
    return c;
}

void GestureChannel::transitTo(std::optional<Entry> next, bool interrupted, int targetKey)
{
    const Configuration start = currentConfiguration();
    const bool repeat = next && m_current && next->id == m_current->id;
    // Cutting a transition to rest continues the move away from the gesture it left.
    const std::uint64_t from = m_current                      ? m_current->id
                               : m_state == State::Transition ? m_transitionFrom
                                                              : 0;
    if (m_current && !repeat) {
        endPhases(*m_current);
        if (m_events) {
            ChannelEvent e{ChannelEvent::GestureEnded};
            e.time = m_time;
            e.id = m_current->id;
            e.interrupted = interrupted;
            m_events->push_back(e);
        }
    } else if (repeat) {
        endPhases(*m_current);
    }
    TransitionSettings settings = m_settings;
    if (next && next->request.variant) settings.variant = *next->request.variant;
    m_targetIsStart = targetKey == 0;
    Configuration end;
    if (next) {
        next->state.seekKey(targetKey >= 0 ? targetKey : next->state.verb().performBeginKey());
        end = next->state.configuration(false);
    } else {
        end = {m_character->restPose(), PoseVelocity::zero(m_character->restPose().size())};
    }
    m_source.reset();
    if (settings.variant == TransitionVariant::LinearFade && m_state == State::Gesture &&
        m_current && !repeat)
        m_source = std::move(m_current);
    else if (settings.variant == TransitionVariant::LinearFade && repeat)
        m_source = *m_current; // the ending cycle fades out while the next one fades in
    m_transition = Transition::generate(m_character->skeleton(), start, end, settings);
    m_transitionTime = 0;
    m_transitionFrom = from;
    if (m_events) {
        ChannelEvent e{ChannelEvent::TransitionBegan};
        e.time = m_time;
        e.id = from;
        e.target = next ? next->id : 0;
        e.variant = settings.variant;
        e.duration = m_transition.duration();
        e.interrupted = interrupted;
        m_events->push_back(e);
    }
    if (repeat) report(ChannelEvent::Repeated, next->id);
    m_current = std::move(next);
    m_state = State::Transition;
    m_interrupt = false;
    m_deferredReported = false;
    if (!m_current) return;
    if (!repeat) report(ChannelEvent::GestureBegan, m_current->id);
    // The phases before the target keytime are covered by the transition.
    const Verb &v = m_current->state.verb();
    const int key = targetKey >= 0 ? targetKey : v.performBeginKey();
    for (int p = 0; p < int(v.phases().size()); ++p)
        if (v.phaseEndKey(p) <= key && v.phaseBeginKey(p) < key) {
            report(ChannelEvent::PhaseBegan, m_current->id, p);
            m_current->open[size_t(p)] = 1;
        }
    if (m_transition.targetPlays()) {
        endPhases(*m_current);
        crossKey(*m_current, key);
    }
}

void GestureChannel::startFromRest()
{
    std::optional<Entry> e = takeNext();
    m_interrupt = false;
    // A clip that does not start in the rest pose is joined by a transition, not a jump.
    e->state.seekKey(0);
    e->state.evaluate(m_scratch);
    const Pose &rest = m_character->restPose();
    float worst = 0;
    for (int j = 0; j < rest.size(); ++j)
        worst = std::max(worst,
                         angleBetween(rest.rotations[size_t(j)], m_scratch.rotations[size_t(j)]));
    if (worst > 0.01f) {
        transitTo(std::move(e), false, 0);
        return;
    }
    m_current = std::move(e);
    m_state = State::Gesture;
    report(ChannelEvent::GestureBegan, m_current->id);
    crossKey(*m_current, 0);
}

float GestureChannel::stepGesture(float dt)
{
    Entry &e = *m_current;
    GestureState &s = e.state;
    const Verb &v = s.verb();
    const int lastKey = v.keytimeCount() - 1;
    const float pos = float(s.segment()) + s.fraction();
    if (pos >= float(lastKey)) { // the clip is over
        if (m_interrupt || !m_queue.empty()) {
            transitTo(takeNext(), m_interrupt);
            return dt;
        }
        endPhases(e);
        if (m_events) {
            ChannelEvent ev{ChannelEvent::GestureEnded};
            ev.time = m_time;
            ev.id = e.id;
            m_events->push_back(ev);
        }
        m_current.reset();
        m_state = State::Rest;
        return dt;
    }
    int stopKey;
    if (m_interrupt) {
        const int p = phaseAhead(e);
        if (p < 0 || !(v.phases()[size_t(p)].vital || v.phases()[size_t(p)].vitalHold)) {
            transitTo(takeNext(), true);
            return dt;
        }
        if (v.phases()[size_t(p)].vitalHold) { // an interrupted gesture skips its vital hold
            s.seekKey(v.phaseEndKey(p));
            crossKey(e, v.phaseEndKey(p));
            return dt;
        }
        if (!m_deferredReported) {
            m_deferredReported = true;
            report(ChannelEvent::InterruptDeferred, e.id, p);
        }
        stopKey = v.phaseEndKey(p);
    } else if (!m_queue.empty() || e.request.repeat || e.request.hold) {
        // A queued gesture takes over once the vital phases after the performing phase
        // are played (thesis 5.2.5); a repetition or a posture turns at its end.
        stopKey = m_queue.empty() ? v.performEndKey() : handOverKey(e);
        if (pos >= float(stopKey)) {
            if (!m_queue.empty()) {
                transitTo(takeNext(), false);
            } else if (e.request.repeat) {
                Entry again;
                again.id = e.id;
                again.request = e.request;
                again.state = GestureState(s.verbPtr(), m_character->restPose());
                again.state.setAdverbs(s.adverbs());
                again.open.assign(e.open.size(), 0);
                transitTo(std::move(again), false);
            } else { // a posture holds
                m_time += dt;
                return 0;
            }
            return dt;
        }
    } else {
        stopKey = lastKey;
    }
    // Moving on from a keytime where the gesture held or was about to hand over: the
    // phases that begin there begin now.
    if (e.deferredBegin >= 0 && dt > 0) crossKey(e, e.deferredBegin);
    // Advance to the next keytime at most, so that every phase boundary is reported.
    const int target = std::min(stopKey, int(std::floor(pos)) + 1);
    const float left = s.advance(dt, target);
    m_time += dt - left;
    if (float(s.segment()) + s.fraction() >= float(target)) {
        // At the end of the performing phase, a gesture that hands over or holds does not
        // begin what follows.
        const bool handsOver = !m_interrupt && target == stopKey && target < lastKey &&
                               (!m_queue.empty() || e.request.repeat || e.request.hold);
        crossKey(e, target, !handsOver);
    }
    return left;
}

float GestureChannel::stepTransition(float dt)
{
    if (m_interrupt) {
        transitTo(takeNext(), true);
        return dt;
    }
    if (!m_current && !m_queue.empty()) { // on the way to rest: what is queued takes over
        transitTo(takeNext(), false);
        return dt;
    }
    if (m_current && m_current->retarget) {
        m_current->retarget = false;
        if (!m_transition.targetPlays()) {
            GestureState &s = m_current->state;
            s.seekKey(m_targetIsStart ? 0 : s.verb().performBeginKey());
            m_transition.retarget(s.configuration(false));
        }
    }
    const float use = std::min(dt, std::max(0.0f, m_transition.duration() - m_transitionTime));
    m_transitionTime += use;
    if (m_transition.targetPlays() && m_current) {
        // The target plays during the baselines' transitions, reporting its phases.
        float left = use;
        for (int guard = 0; left > 0 && guard < 64; ++guard) {
            GestureState &s = m_current->state;
            const int lastKey = s.verb().keytimeCount() - 1;
            const float pos = float(s.segment()) + s.fraction();
            if (pos >= float(lastKey)) break;
            const int target = int(std::floor(pos)) + 1;
            left = s.advance(left, target);
            if (float(s.segment()) + s.fraction() >= float(target)) crossKey(*m_current, target);
        }
    }
    if (m_source) m_source->state.advance(use, m_source->state.verb().keytimeCount() - 1);
    m_time += use;
    if (m_transitionTime < m_transition.duration()) return dt - use;
    if (m_events) {
        ChannelEvent e{ChannelEvent::TransitionEnded};
        e.time = m_time;
        e.target = m_current ? m_current->id : 0;
        m_events->push_back(e);
    }
    m_source.reset();
    if (m_current) {
        if (!m_transition.targetPlays()) {
            endPhases(*m_current);
            crossKey(*m_current, m_targetIsStart ? 0 : m_current->state.verb().performBeginKey());
        }
        m_state = State::Gesture;
    } else {
        m_state = State::Rest;
    }
    return dt - use;
}

void GestureChannel::update(float dt, std::vector<ChannelEvent> *events)
{
    m_events = events;
    m_previous = m_primary;
    float remaining = std::max(dt, 0.0f);
    for (int pass = 0; pass < 256; ++pass) {
        const State state = m_state;
        const std::uint64_t current = this->current();
        const size_t queued = m_queue.size();
        if (m_state == State::Rest) {
            if (!m_queue.empty()) {
                startFromRest();
            } else {
                m_time += remaining;
                remaining = 0;
            }
        } else if (m_state == State::Gesture) {
            remaining = stepGesture(remaining);
        } else {
            remaining = stepTransition(remaining);
        }
        const bool changed =
            state != m_state || current != this->current() || queued != m_queue.size();
        if (remaining <= 0 && !changed) break;
    }
    m_events = nullptr;
    compose();
    m_previousDt = dt;
}

void GestureChannel::compose()
{
    const Pose &rest = m_character->restPose();
    switch (m_state) {
    case State::Rest:
        m_primary.rotations = rest.rotations;
        m_primary.translations = rest.translations;
        break;
    case State::Gesture:
        m_current->state.evaluate(m_primary);
        break;
    case State::Transition:
        if (!m_transition.targetPlays()) {
            m_transition.evaluate(m_transitionTime, m_primary);
        } else {
            if (m_current) {
                m_current->state.evaluate(m_target);
            } else {
                m_target.rotations = rest.rotations;
                m_target.translations = rest.translations;
            }
            if (m_source) m_source->state.evaluate(m_sourcePose);
            m_transition.evaluate(m_transitionTime, m_source ? &m_sourcePose : nullptr, m_target,
                                  m_primary);
        }
        break;
    }
    m_pose.rotations = m_primary.rotations;
    m_pose.translations = m_primary.translations;
    const Clip *secondary = m_character->secondary();
    if (!m_secondaryOn || !secondary) return;
    const float t = float(std::fmod(m_time, double(secondary->duration)));
    sampleClip(*secondary, t, m_secondaryCursor, m_secondaryPose);
    for (size_t k = 0; k < m_secondaryJoints.size(); ++k) {
        const size_t i = size_t(m_secondaryJoints[k]);
        m_pose.rotations[i] =
            m_primary.rotations[i] * (m_secondaryRestInverse[k] * m_secondaryPose.rotations[i]);
        m_pose.translations[i] += m_secondaryPose.translations[i] - rest.translations[i];
    }
}

} // namespace mpml3d::anim
