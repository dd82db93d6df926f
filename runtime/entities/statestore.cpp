#include "statestore.h"

namespace mpml3d {

static StateValue initial(lang::StateType t)
{
    switch (t) {
    case lang::StateType::Float:
    case lang::StateType::Int:
        return StateValue::fromNumber(0, t);
    case lang::StateType::Bool:
        return StateValue::fromBool(false);
    case lang::StateType::String:
        return StateValue::fromText({});
    }
    return {};
}

StateStore::StateStore(const Document &doc, const lang::Registry &registry)
{
    auto add = [&](const QString &entity, const QString &state, StateValue v, bool builtIn) {
        const QString key = entity + u'.' + state;
        if (m_index.contains(key)) return;
        m_index.insert(key, int(m_slots.size()));
        m_slots.push_back({entity, state, std::move(v), builtIn});
    };
    for (int i : doc.elementsNamed(QStringLiteral("Entity"))) {
        const Element &e = doc.element(i);
        const lang::EntityTypeSpec *type =
            registry.entityType(e.attributeValue(QStringLiteral("type")));
        const QString name = e.attributeValue(QStringLiteral("name"));
        if (!type || name.isEmpty()) continue;
        for (const lang::StateSpec &s : type->states) {
            StateValue v = initial(s.type);
            if (s.name == u"attention") v.number = 1; // a user starts out attentive
            add(name, s.name, v, true);
        }
        for (int c : e.children) {
            const Element &p = doc.element(c);
            if (!p.is(lang::ElementKind::StateParameter)) continue;
            const QString t = p.attributeValue(QStringLiteral("type"));
            const lang::StateType st = t == u"float"  ? lang::StateType::Float
                                       : t == u"int"  ? lang::StateType::Int
                                       : t == u"bool" ? lang::StateType::Bool
                                                      : lang::StateType::String;
            add(name, p.attributeValue(QStringLiteral("name")),
                StateValue::parse(st, p.attributeValue(QStringLiteral("value"))), false);
        }
    }
}

int StateStore::slot(QStringView entity, QStringView state) const
{
    return m_index.value(entity.toString() + u'.' + state.toString(), -1);
}

bool StateStore::set(int slot, StateValue value, bool event)
{
    Slot &s = m_slots[size_t(slot)];
    // Keep the slot's declared type; numbers into Int slots are whole.
    if (s.value.isNumber() && value.isNumber())
        value = StateValue::fromNumber(value.number, s.value.type);
    if (s.value == value && s.value.type == value.type) {
        if (event && m_onChange) m_onChange(slot, s.value);
        return false;
    }
    StateValue old = std::move(s.value);
    s.value = std::move(value);
    if (m_onChange) m_onChange(slot, old);
    return true;
}

} // namespace mpml3d
