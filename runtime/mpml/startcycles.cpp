// The validator's check for start links that loop without time passing.
#include "checker.h"

#include <algorithm>

namespace mpml3d::detail {

bool Checker::isInstantLeaf(const Element &e) const
{
    if (!e.command) return false;
    const lang::CommandSpec *spec = m_commandSpecs[size_t(&e - m_doc.elements.data())];
    if (!spec || !spec->instant) return false;
    // A positional "seconds" argument above zero makes the action take time (a ramp).
    for (qsizetype k = 0; k < std::min(spec->args.size(), e.command->args.size()); ++k) {
        const script::Argument &a = e.command->args[k];
        if (a.name.isEmpty() && spec->args[k].name == u"seconds" &&
            a.value.kind == Value::Kind::Number && a.value.number > 0)
            return false;
    }
    return true;
}

void Checker::checkCycles()
{
    const int n = int(m_doc.elements.size());
    // Only a link from an activity's begin or end can close a cycle: nothing starts a
    // perception in zero time, and subaction events (words, phases) take time to come.
    bool anyActivityLink = false;
    for (int i = 0; i < n && !anyActivityLink; ++i) {
        const Attribute *a = m_startOn[size_t(i)];
        if (!a || !a->eventRefs || !m_inBody[size_t(i)]) continue;
        for (const EventRef &r : *a->eventRefs) {
            auto it = m_activities.find(r.name);
            if (it != m_activities.end() && !r.hasIndex() &&
                !el(it->second).is(lang::ElementKind::Perception))
                anyActivityLink = true;
        }
    }
    if (!anyActivityLink) return;
    // Whether an activity can end in the instant it begins. Elements are in document
    // order, so children follow their parent: walk backwards.
    std::vector<char> instant(size_t(n), 0);
    for (int i = n - 1; i >= 0; --i) {
        const Element &e = el(i);
        if (!e.spec || !e.spec->activity) continue;
        if (e.is(lang::ElementKind::Action)) {
            instant[size_t(i)] = isInstantLeaf(e);
            continue;
        }
        bool all = true;
        for (int c : e.children) {
            const Element &child = el(c);
            if (child.spec && child.spec->activity && (!instant[size_t(c)] || hasStartOn(child)))
                all = false;
        }
        instant[size_t(i)] = all && !e.is(lang::ElementKind::Perception);
    }
    // Zero-time edges. Node 2i: element i begins (a perception: fires); 2i+1: it ends.
    struct Edge
    {
        int from, to;
        const EventRef *link; ///< the start link, or null for the plot's own structure
    };
    std::vector<Edge> edges;
    edges.reserve(size_t(3 * n));
    std::vector<int> kids;
    for (int i = 0; i < n; ++i) {
        const Element &e = el(i);
        if (!e.spec || !e.spec->activity || !m_inBody[size_t(i)]) continue;
        if (instant[size_t(i)]) edges.push_back({2 * i, 2 * i + 1, nullptr});
        kids.clear();
        for (int c : e.children)
            if (el(c).spec && el(c).spec->activity) kids.push_back(c);
        if (e.is(lang::ElementKind::Parallel)) {
            for (int c : kids)
                if (!hasStartOn(el(c))) edges.push_back({2 * i, 2 * c, nullptr});
        } else if ((e.is(lang::ElementKind::Sequential) || e.is(lang::ElementKind::Task)) &&
                   !kids.empty()) {
            if (!hasStartOn(el(kids.front()))) edges.push_back({2 * i, 2 * kids.front(), nullptr});
            for (size_t k = 0; k + 1 < kids.size(); ++k)
                if (!hasStartOn(el(kids[k + 1])))
                    edges.push_back({2 * kids[k] + 1, 2 * kids[k + 1], nullptr});
            edges.push_back({2 * kids.back() + 1, 2 * i + 1, nullptr});
        }
        const Attribute *a = m_startOn[size_t(i)];
        if (!a || !a->eventRefs) continue;
        for (const EventRef &r : *a->eventRefs) {
            auto it = m_activities.find(r.name);
            if (it == m_activities.end() || r.hasIndex()) continue;
            const int src = it->second;
            const bool perception = el(src).is(lang::ElementKind::Perception);
            if (!perception && r.point == EventRef::Point::None) continue;
            const int node = !perception && r.point == EventRef::Point::End ? 2 * src + 1 : 2 * src;
            edges.push_back({node, 2 * i, &r});
        }
    }
    if (std::none_of(edges.begin(), edges.end(), [](const Edge &x) { return x.link; }))
        return; // no start link, no loop
    // Compressed adjacency.
    const int nodes = 2 * n;
    std::vector<int> first(size_t(nodes + 1), 0), target(edges.size());
    for (const Edge &x : edges)
        ++first[size_t(x.from + 1)];
    for (int v = 0; v < nodes; ++v)
        first[size_t(v + 1)] += first[size_t(v)];
    {
        std::vector<int> fill(first.begin(), first.end() - 1);
        for (const Edge &x : edges)
            target[size_t(fill[size_t(x.from)]++)] = x.to;
    }
    // Tarjan's strongly connected components, iteratively.
    std::vector<int> index(size_t(nodes), -1), low(size_t(nodes), 0), comp(size_t(nodes), -1);
    std::vector<char> onStack(size_t(nodes), 0);
    std::vector<int> stack;
    std::vector<std::pair<int, int>> work;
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
