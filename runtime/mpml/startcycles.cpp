// The validator's check for start links that loop without time passing.
#include "checker.h"

#include <algorithm>

namespace mpml3d::detail {

bool Checker::isInstantLeaf(const lang::CommandSpec &spec, const script::Command &c) const
{
    if (!spec.instant) return false;
    // A positional "seconds" argument above zero makes the action take time (a ramp).
    for (qsizetype k = 0; k < std::min(spec.args.size(), qsizetype(c.args.size())); ++k) {
        const script::Argument &a = c.args[size_t(k)];
        if (a.name.isEmpty() && spec.args[k].name == u"seconds" &&
            a.value.kind == Value::Kind::Number && a.value.number > 0)
            return false;
    }
    return true;
}

// Works on the compact per-element arrays that the earlier passes filled (kinds, flags,
// parents, start links) and never on the elements themselves: on a large document they
// are far apart in memory.
void Checker::checkCycles()
{
    using lang::ElementKind;
    const int n = int(m_doc.elements.size());
    // Only a link from an activity's begin or end can close a cycle: nothing starts a
    // perception in zero time, and subaction events (words, phases) take time to come.
    if (std::none_of(m_startLinks.begin(), m_startLinks.end(), [&](const StartLink &l) {
            return m_kinds[size_t(l.source)] != ElementKind::Perception;
        }))
        return;
    auto activity = [&](int i) { return (m_flags[size_t(i)] & Activity) != 0; };
    auto startOn = [&](int i) { return (m_flags[size_t(i)] & StartOn) != 0; };
    // Whether an activity can end in the instant it begins: an instant action, or a
    // container whose activities all can and wait for no start link. Children follow
    // their parent: walk backwards, each child telling its parent.
    PooledVector<char> instant(size_t(n), 0), all(size_t(n), 1);
    for (int i = n - 1; i >= 0; --i) {
        if (!activity(i)) continue;
        const ElementKind kind = m_kinds[size_t(i)];
        instant[size_t(i)] = kind == ElementKind::Action ? (m_flags[size_t(i)] & InstantLeaf) != 0
                             : kind == ElementKind::Perception ? 0
                                                               : all[size_t(i)];
        const int p = m_parents[size_t(i)];
        if (p >= 0 && activity(p) && (!instant[size_t(i)] || startOn(i))) all[size_t(p)] = 0;
    }
    // Zero-time edges. Node 2i: element i begins (a perception: fires); 2i+1: it ends.
    struct Edge
    {
        int from, to;
        const EventRef *link; ///< the start link, or null for the plot's own structure
    };
    PooledVector<Edge> edges;
    edges.reserve(size_t(3 * n));
    PooledVector<int> lastKid(size_t(n), -1); ///< of sequences and tasks, so far
    for (int i = 0; i < n; ++i) {
        if (!activity(i) || !isInBody(i)) continue;
        if (instant[size_t(i)]) edges.push_back({2 * i, 2 * i + 1, nullptr});
        // The edge from the parent's structure into this activity.
        const int p = m_parents[size_t(i)];
        if (p < 0 || !activity(p)) continue;
        const ElementKind parent = m_kinds[size_t(p)];
        if (parent == ElementKind::Parallel) {
            if (!startOn(i)) edges.push_back({2 * p, 2 * i, nullptr});
        } else if (parent == ElementKind::Sequential || parent == ElementKind::Task) {
            const int previous = lastKid[size_t(p)];
            if (!startOn(i))
                edges.push_back({previous < 0 ? 2 * p : 2 * previous + 1, 2 * i, nullptr});
            lastKid[size_t(p)] = i;
        }
    }
    // A sequence or task ends when its last activity does.
    for (int p = 0; p < n; ++p)
        if (lastKid[size_t(p)] >= 0)
            edges.push_back({2 * lastKid[size_t(p)] + 1, 2 * p + 1, nullptr});
    // The start links, in document order.
    for (const StartLink &l : m_startLinks) {
        const bool perception = m_kinds[size_t(l.source)] == ElementKind::Perception;
        if (!perception && l.ref->point == EventRef::Point::None) continue;
        const int node =
            !perception && l.ref->point == EventRef::Point::End ? 2 * l.source + 1 : 2 * l.source;
        edges.push_back({node, 2 * l.element, l.ref});
    }
    if (std::none_of(edges.begin(), edges.end(), [](const Edge &x) { return x.link; }))
        return; // no start link, no loop
    // Compressed adjacency.
    const int nodes = 2 * n;
    PooledVector<int> first(size_t(nodes + 1), 0), target(edges.size());
    for (const Edge &x : edges)
        ++first[size_t(x.from + 1)];
    for (int v = 0; v < nodes; ++v)
        first[size_t(v + 1)] += first[size_t(v)];
    {
        PooledVector<int> fill(first.begin(), first.end() - 1);
        for (const Edge &x : edges)
            target[size_t(fill[size_t(x.from)]++)] = x.to;
    }
    // Tarjan's strongly connected components, iteratively.
    PooledVector<int> index(size_t(nodes), -1), low(size_t(nodes), 0), comp(size_t(nodes), -1);
    PooledVector<char> onStack(size_t(nodes), 0);
    PooledVector<int> stack;
    PooledVector<std::pair<int, int>> work;
    int counter = 0, comps = 0;
    for (int start = 0; start < nodes; ++start) {
        if (index[size_t(start)] >= 0 || first[size_t(start)] == first[size_t(start + 1)]) continue;
        work.assign(1, {start, first[size_t(start)]});
        index[size_t(start)] = low[size_t(start)] = counter++;
        stack.push_back(start);
        onStack[size_t(start)] = 1;
        while (!work.empty()) {
            auto &[v, next] = work.back();
            if (next < first[size_t(v + 1)]) {
                const int w = target[size_t(next++)];
                if (index[size_t(w)] < 0) {
                    index[size_t(w)] = low[size_t(w)] = counter++;
                    stack.push_back(w);
                    onStack[size_t(w)] = 1;
                    work.push_back({w, first[size_t(w)]});
                } else if (onStack[size_t(w)]) {
                    low[size_t(v)] = std::min(low[size_t(v)], index[size_t(w)]);
                }
                continue;
            }
            const int finished = v;
            if (low[size_t(finished)] == index[size_t(finished)]) {
                int w;
                do {
                    w = stack.back();
                    stack.pop_back();
                    onStack[size_t(w)] = 0;
                    comp[size_t(w)] = comps;
                } while (w != finished);
                ++comps;
            }
            work.pop_back();
            if (!work.empty())
                low[size_t(work.back().first)] =
                    std::min(low[size_t(work.back().first)], low[size_t(finished)]);
        }
    }
    // A component that holds a start link loops; report each component once, at its
    // first link, with the others as related places.
    QSet<int> reported;
    for (const Edge &x : edges) {
        const int c = comp[size_t(x.from)];
        if (!x.link || c != comp[size_t(x.to)] || reported.contains(c)) continue;
        reported.insert(c);
        const Element &looped = el(x.to / 2);
        Diagnostic &d =
            error(x.link->span, QStringLiteral("start-cycle"),
                  QStringLiteral("this start link closes a cycle in which no "
                                 "time passes ('%1' starts again in the same "
                                 "instant, forever); let something that takes "
                                 "time happen in between or remove the link")
                      .arg(looped.attributeValue(QStringLiteral("name"), looped.name.toString())));
        for (const Edge &y : edges)
            if (y.link && y.link != x.link && comp[size_t(y.from)] == c && comp[size_t(y.to)] == c)
                related(d, y.link->span, QStringLiteral("part of the same cycle"));
    }
}

} // namespace mpml3d::detail
