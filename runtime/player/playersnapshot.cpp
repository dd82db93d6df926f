// The read-only snapshot of the plot: every activity's phase and since when, the task
// managers, the channels and the states.
#include "player_p.h"

namespace mpml3d::player {

using namespace detail;

const Player::Snapshot::Activity *Player::Snapshot::activity(int id) const
{
    const auto it = std::lower_bound(activities.begin(), activities.end(), id,
                                     [](const Activity &a, int x) { return a.id < x; });
    return it != activities.end() && it->id == id ? &*it : nullptr;
}

Player::Snapshot Player::snapshot() const
{
    Snapshot s;
    s.time = m_time;
    // Activities in document order: their ids ascend, so activity() can search them.
    std::vector<int> order(m_activities.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = int(i);
    std::sort(order.begin(), order.end(), [this](int x, int y) {
        return m_activities[size_t(x)].element < m_activities[size_t(y)].element;
    });
    for (int i : order) {
        const Activity &a = m_activities[size_t(i)];
        Snapshot::Activity out;
        out.id = a.element;
        out.kind = a.kind;
        out.name = a.name;
        out.parent = a.parent >= 0 ? m_activities[size_t(a.parent)].element : -1;
        out.phase = Snapshot::Phase(int(Phase(a.phase)));
        out.since = a.phase.since();
        out.preempted = a.preempted;
        out.channel = a.channel;
        s.activities.push_back(std::move(out));
    }
    for (const Manager &m : m_managers) {
        Snapshot::Manager out;
        out.name = m.name;
        out.running = m.running >= 0 ? m_activities[size_t(m.running)].element : -1;
        for (int w : m.waiting)
            out.waiting.push_back(m_activities[size_t(w)].element);
        s.managers.push_back(std::move(out));
    }
    // Four channels per entity, in the order of their bases.
    s.channels.resize(m_channels.size());
    for (auto it = m_channelBase.cbegin(); it != m_channelBase.cend(); ++it)
        for (int k = 0; k < 4 && it.value() + k < int(s.channels.size()); ++k) {
            s.channels[size_t(it.value() + k)].entity = it.key();
            s.channels[size_t(it.value() + k)].kind = Snapshot::ChannelKind(k);
        }
    for (size_t c = 0; c < m_channels.size(); ++c)
        for (int q : m_channels[c].queue)
            s.channels[c].queued.push_back(m_activities[size_t(q)].element);
    for (const Activity &a : m_activities) {
        if (a.channel < 0) continue;
        Snapshot::Channel &ch = s.channels[size_t(a.channel)];
        if (a.phase == Phase::Running)
            ch.running.push_back(a.element);
        else if (a.phase == Phase::Queued &&
                 std::find(ch.queued.begin(), ch.queued.end(), a.element) == ch.queued.end())
            ch.queued.push_back(a.element); // waits on the entity's body (the engine's queue)
    }
    for (int slot = 0; slot < m_states->slotCount(); ++slot) {
        const StateStore::Slot &st = m_states->at(slot);
        s.states.push_back({st.entity, st.state, st.value});
    }
    return s;
}

} // namespace mpml3d::player
