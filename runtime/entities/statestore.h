#pragma once

#include "statevalue.h"

#include "mpml/document.h"

#include <QHash>
#include <QString>
#include <functional>
#include <vector>

namespace mpml3d {

/// Every state of every entity of a presentation, addressed by a slot number: the
/// built-in states of each entity's type and its StateParameters (with their initial
/// values). Built once from a validated document.
class StateStore
{
public:
    struct Slot
    {
        QString entity;
        QString state;
        StateValue value;
        bool builtIn = false;
    };

    explicit StateStore(const Document &doc,
                        const lang::Registry &registry = lang::Registry::builtin());

    /// The slot of entity.state, or -1.
    int slot(QStringView entity, QStringView state) const;
    int slotCount() const { return int(m_slots.size()); }
    const Slot &at(int slot) const { return m_slots[size_t(slot)]; }
    const StateValue &value(int slot) const { return m_slots[size_t(slot)].value; }

    /// Sets a state; an Int slot rounds toward zero. Returns whether the value changed,
    /// and then calls the change callback with the old value. With `event` the callback
    /// runs even for an unchanged value: a word said twice is two events.
    bool set(int slot, StateValue value, bool event = false);

    using ChangeCallback = std::function<void(int slot, const StateValue &old)>;
    void setChangeCallback(ChangeCallback cb) { m_onChange = std::move(cb); }

private:
    std::vector<Slot> m_slots;
    QHash<QString, int> m_index; ///< "entity.state" -> slot
    ChangeCallback m_onChange;
};

} // namespace mpml3d
