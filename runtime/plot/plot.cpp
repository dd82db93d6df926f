#include "plot.h"

#include <algorithm>

namespace mpml3d::plot {

int Entity::stateIndex(QStringView state) const
{
    for (size_t i = 0; i < states.size(); ++i)
        if (lang::sameName(states[i].name, state)) return int(i);
    return -1;
}

QStringView Entity::property(QStringView key) const
{
    QStringView value;
    for (const auto &[n, v] : properties)
        if (n == key) value = v; // the last one counts, as the player reads them
    return value;
}

Plot::Plot(std::shared_ptr<const Document> document, Parts parts)
    : m_document(std::move(document)), m_parts(std::move(parts))
{
    for (const Activity &a : m_parts.activities)
        if (a.kind == lang::ElementKind::Task) m_tasks.push_back(a.id);
}

template<typename T> static const T *byId(const std::vector<T> &items, int id)
{
    auto it = std::lower_bound(items.begin(), items.end(), id,
                               [](const T &x, int i) { return x.id < i; });
    return it != items.end() && it->id == id ? &*it : nullptr;
}

const Activity *Plot::activity(int id) const
{
    return byId(m_parts.activities, id);
}

const Perception *Plot::perception(int id) const
{
    return byId(m_parts.perceptions, id);
}

const Activity *Plot::activityNamed(QStringView name) const
{
    for (const Reference &r : m_parts.references)
        if (r.use == Use::Definition && r.target == Target::Activity &&
            lang::sameName(activity(r.index)->name, name))
            return activity(r.index);
    return nullptr;
}

const Perception *Plot::perceptionNamed(QStringView name) const
{
    for (const Perception &p : m_parts.perceptions)
        if (lang::sameName(p.name, name)) return &p;
    return nullptr;
}

int Plot::entityIndex(QStringView name) const
{
    for (size_t i = 0; i < m_parts.entities.size(); ++i)
        if (lang::sameName(m_parts.entities[i].name, name)) return int(i);
    return -1;
}

std::vector<const Link *> Plot::linksTo(int target) const
{
    std::vector<const Link *> out;
    for (const Link &l : m_parts.links)
        if (l.target == target) out.push_back(&l);
    return out;
}

std::vector<const Link *> Plot::linksFrom(int source) const
{
    std::vector<const Link *> out;
    for (const Link &l : m_parts.links)
        if (l.source == source && l.kind != Link::Kind::StartImmediately) out.push_back(&l);
    return out;
}

const Reference *Plot::referenceAt(qsizetype index) const
{
    const auto &refs = m_parts.references;
    // The first whose end is not before the index; spans do not overlap.
    auto it = std::lower_bound(refs.begin(), refs.end(), index,
                               [](const Reference &r, qsizetype i) { return r.span.end < i; });
    return it != refs.end() && it->span.begin <= index ? &*it : nullptr;
}

bool Plot::sameTarget(const Reference &a, const Reference &b)
{
    auto entityOf = [](const Reference &r) {
        // A manager belongs to the entity of the same index.
        return r.target == Target::Manager ? Target::Entity : r.target;
    };
    return entityOf(a) == entityOf(b) && a.index == b.index &&
           (a.target != Target::State || a.state == b.state);
}

const Reference *Plot::definitionOf(const Reference &r) const
{
    for (const Reference &d : m_parts.references)
        if (d.use == Use::Definition && sameTarget(d, r)) return &d;
    return nullptr;
}

QString Plot::targetName(const Reference &r) const
{
    switch (r.target) {
    case Target::Entity:
    case Target::Manager:
        return m_parts.entities[size_t(r.index)].name.toString();
    case Target::State: {
        const Entity &e = m_parts.entities[size_t(r.index)];
        return e.name.toString() + u'.' + e.states[size_t(r.state)].name.toString();
    }
    case Target::Activity:
        return activity(r.index)->name.toString();
    case Target::Perception:
        return perception(r.index)->name.toString();
    }
    return {};
}

} // namespace mpml3d::plot
