#include "editor/curves/transitioncapture.h"

#include "anim/quat.h"

#include <algorithm>

namespace mpml3d::curves {

const std::deque<CapturedTransition> &TransitionCapture::of(const QString &entity) const
{
    static const std::deque<CapturedTransition> none;
    const auto it = m_kept.constFind(entity);
    return it == m_kept.constEnd() ? none : *it;
}

void TransitionCapture::clear()
{
    m_kept.clear();
    m_adverbs.clear();
}

void TransitionCapture::gesture(const player::GestureEvent &e)
{
    if (!e.begin || !e.id) return;
    std::vector<std::pair<QString, double>> a;
    for (const player::GestureEvent::Adverb &x : e.adverbs)
        a.emplace_back(x.name, x.value);
    m_adverbs.insert(e.id, std::move(a));
}

void TransitionCapture::transition(const player::TransitionEvent &e)
{
    if (!e.transition) return;
    CapturedTransition c;
    c.time = e.time;
    c.entity = e.entity;
    c.from = e.from;
    c.to = e.to;
    c.fromId = e.fromId;
    c.toId = e.toId;
    c.transition = *e.transition;
    c.fromAdverbs = m_adverbs.value(e.fromId);
    c.toAdverbs = m_adverbs.value(e.toId);
    std::deque<CapturedTransition> &kept = m_kept[e.entity];
    kept.push_back(std::move(c));
    while (kept.size() > size_t(kKept))
        kept.pop_front();
    Q_EMIT captured(e.entity);
}

namespace {

std::vector<float> adverbValues(const anim::Verb &verb,
                                const std::vector<std::pair<QString, double>> &named)
{
    std::vector<float> v;
    for (const anim::AdverbDimension &a : verb.definition().adverbs) {
        float x = a.defaultValue;
        for (const auto &[name, value] : named)
            if (name.toStdString() == a.name) x = float(value);
        v.push_back(x);
    }
    return v;
}

float poseDistance(const anim::Pose &a, const anim::Pose &b)
{
    float sum = 0;
    for (int j = 0; j < a.size(); ++j)
        sum += anim::angleBetween(a.rotations[size_t(j)], b.rotations[size_t(j)]) +
               glm::length(a.translations[size_t(j)] - b.translations[size_t(j)]);
    return sum;
}

} // namespace

anim::TransitionCase caseOf(const CapturedTransition &captured, const anim::Character &character,
                            const anim::TransitionSettings &settings)
{
    anim::TransitionCase c;
    c.settings = settings;
    c.played = captured.transition;
    const anim::Pose &rest = character.restPose();
    if (const int g = character.findGesture(captured.from.toStdString());
        g >= 0 && captured.fromId) {
        c.from = character.verb(g);
        c.fromAdverbs = adverbValues(*c.from, captured.fromAdverbs);
        anim::GestureState s(c.from, rest);
        s.setAdverbs(c.fromAdverbs);
        // The cut: where the gesture's pose is the transition's start, to the millisecond
        // and then to a tenth of it around the best.
        anim::Pose p = rest;
        const anim::Pose &start = captured.transition.start().pose;
        float best = 0, bestDistance = INFINITY;
        const float duration = s.duration();
        for (float t = 0; t <= duration; t += 1e-3f) {
            s.evaluateAt(t, p);
            if (const float d = poseDistance(p, start); d < bestDistance)
                bestDistance = d, best = t;
        }
        for (float t = std::max(0.0f, best - 1e-3f); t <= std::min(duration, best + 1e-3f);
             t += 1e-4f) {
            s.evaluateAt(t, p);
            if (const float d = poseDistance(p, start); d < bestDistance)
                bestDistance = d, best = t;
        }
        c.cut = best;
    }
    if (const int g = character.findGesture(captured.to.toStdString()); g >= 0 && captured.toId) {
        c.to = character.verb(g);
        c.toAdverbs = adverbValues(*c.to, captured.toAdverbs);
        anim::GestureState s(c.to, rest);
        s.setAdverbs(c.toAdverbs);
        anim::Pose p = rest;
        float bestDistance = INFINITY;
        for (int key : {c.to->performBeginKey(), 0}) {
            s.seekKey(key);
            s.evaluate(p);
            if (const float d = poseDistance(p, captured.transition.end().pose); d < bestDistance)
                bestDistance = d, c.toKey = key;
        }
    }
    return c;
}

} // namespace mpml3d::curves
