#include "perceptions.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::plot {

using script::Expr;

static StateValue literalValue(const script::Value &v)
{
    return StateValue::fromLiteral(v);
}

Condition Condition::compile(const script::ExprTree &tree, const StateStore &states)
{
    Condition c;
    c.m_root = tree.root;
    c.m_nodes.reserve(tree.nodes.size());
    for (const Expr &e : tree.nodes) {
        Node n{e.op, {}, -1, e.lhs, e.rhs};
        if (e.op == Expr::Op::Literal) n.literal = literalValue(e.literal);
        if (e.op == Expr::Op::State) {
            n.slot = states.slot(e.entity, e.state);
            if (n.slot >= 0 &&
                std::find(c.m_slots.begin(), c.m_slots.end(), n.slot) == c.m_slots.end())
                c.m_slots.push_back(n.slot);
        }
        c.m_nodes.push_back(std::move(n));
    }
    return c;
}

StateValue Condition::evaluate(const StateStore &states) const
{
    return m_root < 0 ? StateValue::fromBool(false) : eval(states, m_root);
}

bool Condition::holds(const StateStore &states) const
{
    const StateValue v = evaluate(states);
    return v.type == lang::StateType::Bool && v.boolean;
}

StateValue Condition::eval(const StateStore &states, int index) const
{
    const Node &n = m_nodes[size_t(index)];
    auto num = [&](int i) { return eval(states, i).number; };
    auto truth = [&](int i) {
        const StateValue v = eval(states, i);
        return v.type == lang::StateType::Bool && v.boolean;
    };
    switch (n.op) {
    case Expr::Op::Literal:
        return n.literal;
    case Expr::Op::State:
        return n.slot >= 0 ? states.value(n.slot) : StateValue::fromBool(false);
    case Expr::Op::Not:
        return StateValue::fromBool(!truth(n.lhs));
    case Expr::Op::Neg:
        return StateValue::fromNumber(-num(n.lhs));
    case Expr::Op::And:
        return StateValue::fromBool(truth(n.lhs) && truth(n.rhs));
    case Expr::Op::Or:
        return StateValue::fromBool(truth(n.lhs) || truth(n.rhs));
    case Expr::Op::Eq:
        return StateValue::fromBool(eval(states, n.lhs) == eval(states, n.rhs));
    case Expr::Op::Ne:
        return StateValue::fromBool(!(eval(states, n.lhs) == eval(states, n.rhs)));
    case Expr::Op::Lt:
        return StateValue::fromBool(num(n.lhs) < num(n.rhs));
    case Expr::Op::Le:
        return StateValue::fromBool(num(n.lhs) <= num(n.rhs));
    case Expr::Op::Gt:
        return StateValue::fromBool(num(n.lhs) > num(n.rhs));
    case Expr::Op::Ge:
        return StateValue::fromBool(num(n.lhs) >= num(n.rhs));
    case Expr::Op::Add:
        return StateValue::fromNumber(num(n.lhs) + num(n.rhs));
    case Expr::Op::Sub:
        return StateValue::fromNumber(num(n.lhs) - num(n.rhs));
    case Expr::Op::Mul:
        return StateValue::fromNumber(num(n.lhs) * num(n.rhs));
    case Expr::Op::Div:
        return StateValue::fromNumber(num(n.lhs) / num(n.rhs));
    case Expr::Op::Mod:
        return StateValue::fromNumber(std::fmod(num(n.lhs), num(n.rhs)));
    }
    return StateValue::fromBool(false);
}

Perceptions::Perceptions(const Document &doc, const StateStore &states)
    : m_readers(size_t(states.slotCount()))
{
    for (int i : doc.elementsNamed(QStringLiteral("Perception"))) {
        const Element &e = doc.element(i);
        Perception p;
        p.name = e.attributeValue(QStringLiteral("name"));
        p.element = i;
        if (const Attribute *c = e.attribute(QStringLiteral("condition")); c && c->condition)
            p.condition = Condition::compile(*c->condition, states);
        if (e.trigger) {
            const script::Trigger &t = *e.trigger;
            p.kind = t.kind == script::Trigger::Kind::OnEvent ? Kind::OnEvent : Kind::OnChange;
            p.triggerSlot = states.slot(t.entity.text, t.state.text);
            if (p.kind == Kind::OnEvent) {
                p.eventValue = literalValue(t.value);
                if (p.triggerSlot >= 0 && states.value(p.triggerSlot).isNumber())
                    p.eventValue =
                        StateValue::fromNumber(t.value.number, states.value(p.triggerSlot).type);
            }
        } else if (p.condition) {
            p.held = p.condition->holds(states);
        } else {
            continue; // neither trigger nor condition: the validator reports it
        }
        const int index = int(m_perceptions.size());
        if (p.triggerSlot >= 0) m_readers[size_t(p.triggerSlot)].push_back(index);
        if (p.condition && p.kind == Kind::ConditionOnly)
            for (int s : p.condition->readSlots())
                if (m_readers[size_t(s)].empty() || m_readers[size_t(s)].back() != index)
                    m_readers[size_t(s)].push_back(index);
        m_perceptions.push_back(std::move(p));
    }
}

void Perceptions::stateChanged(int slot, const StateValue &old, const StateStore &states,
                               std::vector<int> &fired)
{
    Q_UNUSED(old);
    for (int index : m_readers[size_t(slot)]) {
        Perception &p = m_perceptions[size_t(index)];
        switch (p.kind) {
        case Kind::OnEvent:
            if (slot == p.triggerSlot && states.value(slot) == p.eventValue &&
                (!p.condition || p.condition->holds(states)))
                fired.push_back(index);
            break;
        case Kind::OnChange:
            if (slot == p.triggerSlot && (!p.condition || p.condition->holds(states)))
                fired.push_back(index);
            break;
        case Kind::ConditionOnly: {
            const bool now = p.condition->holds(states);
            if (now && !p.held) fired.push_back(index);
            p.held = now;
            break;
        }
        }
    }
}

} // namespace mpml3d::plot
