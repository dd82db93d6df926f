#pragma once

#include "anim/character.h"
#include "anim/transitionsamples.h"
#include "player/events.h"

#include <QHash>
#include <QObject>

#include <deque>

namespace mpml3d::curves {

/// A transition as it played on a body, with what the view needs to show around it.
struct CapturedTransition
{
    double time = 0; ///< when it began (presentation time)
    QString entity, from, to;
    std::uint64_t fromId = 0, toId = 0;
    anim::Transition transition; ///< the engine's, copied as it began
    /// The adverbs the two gestures began with (name, value), empty for rest.
    std::vector<std::pair<QString, double>> fromAdverbs, toAdverbs;
};

/// Keeps the last transitions of every body of a run (PlayerObserver::transition), with the
/// adverbs their gestures began with (PlayerObserver::gesture).
class TransitionCapture : public QObject, public player::PlayerObserver
{
    Q_OBJECT

public:
    explicit TransitionCapture(QObject *parent = nullptr) : QObject(parent) {}
    static constexpr int kKept = 12; ///< per entity

    const std::deque<CapturedTransition> &of(const QString &entity) const;
    void clear();

    void gesture(const player::GestureEvent &e) override;
    void transition(const player::TransitionEvent &e) override;

Q_SIGNALS:
    void captured(const QString &entity);

private:
    QHash<QString, std::deque<CapturedTransition>> m_kept;
    QHash<std::uint64_t, std::vector<std::pair<QString, double>>> m_adverbs; ///< by gesture id
};

/// The study of a captured transition: its transition as played, the predecessor cut where
/// its pose is the transition's start (sought over the gesture at its adverbs), the
/// successor at the keytime whose configuration is the transition's end.
anim::TransitionCase caseOf(const CapturedTransition &captured, const anim::Character &character,
                            const anim::TransitionSettings &settings);

} // namespace mpml3d::curves
