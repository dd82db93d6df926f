#pragma once

#include "entities/statestore.h"
#include "mpml/document.h"

#include <optional>
#include <vector>

namespace mpml3d::plot {

/// A condition compiled against a StateStore: entity.state references become slots.
class Condition
{
public:
    /// Compiles a validated condition; a reference that does not resolve reads as false.
    static Condition compile(const script::ExprTree &tree, const StateStore &states);

    StateValue evaluate(const StateStore &states) const;
    bool holds(const StateStore &states) const;                   ///< a true boolean result
    const std::vector<int> &readSlots() const { return m_slots; } ///< the states it reads

private:
    struct Node
    {
        script::Expr::Op op;
        StateValue literal;
        int slot = -1;
        int lhs = -1, rhs = -1;
    };
    StateValue eval(const StateStore &states, int node) const;

    std::vector<Node> m_nodes;
    int m_root = -1;
    std::vector<int> m_slots;
};

/// The perceptions of a presentation (thesis 4.3, 6.1.4), indexed by the states they
/// read: a state change costs in proportion to the perceptions that read that state, and
/// a step without changes costs nothing. A perception fires on an edge, not while a
/// condition merely holds:
/// - onEvent(e, "s", v): when e.s takes the value v (and the condition, if any, holds);
/// - onChange(e, "s"): when e.s changes (and the condition holds);
/// - condition only: when the condition turns from false to true.
class Perceptions
{
public:
    Perceptions(const Document &doc, const StateStore &states);

    int count() const { return int(m_perceptions.size()); }
    const QString &name(int p) const { return m_perceptions[size_t(p)].name; }
    int element(int p) const { return m_perceptions[size_t(p)].element; }
    /// How many perceptions read a slot (trigger or condition).
    int readerCount(int slot) const { return int(m_readers[size_t(slot)].size()); }

    /// A state changed from `old` to its current value (also for a repeated event such as
    /// the same word said twice). Appends the perceptions that fire, in document order.
    void stateChanged(int slot, const StateValue &old, const StateStore &states,
                      std::vector<int> &fired);

private:
    enum class Kind { OnEvent, OnChange, ConditionOnly };
    struct Perception
    {
        QString name;
        int element = -1;
        Kind kind = Kind::ConditionOnly;
        int triggerSlot = -1;
        StateValue eventValue;
        std::optional<Condition> condition;
        bool held = false; ///< ConditionOnly: the condition's last value
    };
    std::vector<Perception> m_perceptions;
    std::vector<std::vector<int>> m_readers; ///< slot -> perceptions, ascending
};

} // namespace mpml3d::plot
