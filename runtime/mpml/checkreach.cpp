// The validator's reach check (issue 18): what in the plot can never start or fire.
#include "checker.h"

namespace mpml3d::detail {

// Which activities can ever run, from the links alone: the Body starts its startImmediately
// tasks, perceptions may fire at any time, a running activity starts its children (those
// with a startOn once it fires), its events fire the links that listen to them, and a
// running scene.startTask starts its task. Conditions, Selected's choice and timing are not
// looked at, so "can run" is generous and "never runs" is certain. Works on the compact
// per-element arrays; an element is read only for a message.
void Checker::checkReach()
{
    using lang::ElementKind;
    const int n = int(m_doc.elements.size());
    auto inPlot = [&](int i) {
        return (m_flags[size_t(i)] & (Activity | InBody)) == (Activity | InBody);
    };
    auto isTask = [&](int i) { return m_kinds[size_t(i)] == ElementKind::Task; };
    auto isPerception = [&](int i) { return m_kinds[size_t(i)] == ElementKind::Perception; };

    // Adjacency in flat arrays: per element its children, the start links that listen to
    // it, the tasks it starts by name.
    auto csr = [n](auto &&each, PooledVector<int> &first, PooledVector<int> &items) {
        first.assign(size_t(n) + 1, 0);
        each([&](int from, int) { ++first[size_t(from) + 1]; });
        for (int i = 0; i < n; ++i)
            first[size_t(i) + 1] += first[size_t(i)];
        items.assign(size_t(first[size_t(n)]), -1);
        PooledVector<int> fill(first.begin(), first.end() - 1);
        each([&](int from, int to) { items[size_t(fill[size_t(from)]++)] = to; });
    };
    // The activity an activity is in, past any unknown element between them (an error of
    // its own, whose content still runs with its container as far as this check goes).
    // Parents come before their children: `nearest` is the element itself when it is an
    // activity, else its parent's nearest.
    PooledVector<int> up(size_t(n), -1), nearest(size_t(n), -1);
    for (int i = 0; i < n; ++i) {
        const int p = m_parents[size_t(i)];
        up[size_t(i)] = p >= 0 ? nearest[size_t(p)] : -1;
        nearest[size_t(i)] = inPlot(i) ? i : up[size_t(i)];
    }
    PooledVector<int> childFirst, children, linkFirst, links, startFirst, starts;
    csr(
        [&](auto &&add) {
            for (int i = 0; i < n; ++i)
                if (inPlot(i) && up[size_t(i)] >= 0) add(up[size_t(i)], i);
        },
        childFirst, children);
    csr(
        [&](auto &&add) {
            for (const SyncLink &l : m_syncLinks)
                if (l.startOn) add(l.source, l.element);
        },
        linkFirst, links);
    csr(
        [&](auto &&add) {
            for (const TaskStart &s : m_taskStarts)
                add(s.element, s.task);
        },
        startFirst, starts);

    PooledVector<char> runs(size_t(n), 0), fired(size_t(n), 0);
    PooledVector<int> queue;
    auto mayStart = [&](int i) {
        if (runs[size_t(i)] || !inPlot(i)) return;
        runs[size_t(i)] = 1;
        queue.push_back(i);
    };
    // An activity whose start link fired: a task starts; a child starts when its parent
    // runs (now, or later: then its parent's turn starts it).
    auto fire = [&](int i) {
        fired[size_t(i)] = 1;
        const int p = up[size_t(i)];
        if (isTask(i) || (p >= 0 && runs[size_t(p)])) mayStart(i);
    };
    for (int i = 0; i < n; ++i) {
        if (!inPlot(i)) continue;
        if (isPerception(i)) mayStart(i);
        // What an unresolved startOn meant to wait for is not known: assume it happens.
        if (m_flags[size_t(i)] & UnlinkedStart) fired[size_t(i)] = 1;
        if (isTask(i) && (m_flags[size_t(i)] & UnlinkedStart)) mayStart(i);
    }
    for (const TaskStart &s : m_taskStarts)
        if (m_kinds[size_t(s.element)] == ElementKind::Body) mayStart(s.task);
    for (size_t q = 0; q < queue.size(); ++q) {
        const int i = queue[q];
        for (int k = childFirst[size_t(i)]; k < childFirst[size_t(i) + 1]; ++k) {
            const int c = children[size_t(k)];
            if (!(m_flags[size_t(c)] & StartOn) || fired[size_t(c)]) mayStart(c);
        }
        for (int k = linkFirst[size_t(i)]; k < linkFirst[size_t(i) + 1]; ++k)
            fire(links[size_t(k)]);
        for (int k = startFirst[size_t(i)]; k < startFirst[size_t(i) + 1]; ++k)
            mayStart(starts[size_t(k)]);
    }

    auto taskOf = [&](int i) {
        while (i >= 0 && !isTask(i))
            i = up[size_t(i)];
        return i;
    };
    auto nameSpan = [&](int i) {
        const Element &e = el(i);
        const Attribute *name = e.attribute(u"name");
        return name ? name->valueSpan : e.nameSpan;
    };
    auto nameOf = [&](int i) {
        const Attribute *name = el(i).attribute(u"name");
        return name ? name->value.toString() : QString();
    };
    // An unnamed task or perception, or one whose name another uses too, has an error of
    // its own, and nothing can name it: no warning adds to that.
    auto uniquelyNamed = [&](int i) {
        const Attribute *name = el(i).attribute(u"name");
        if (!name || name->value.isEmpty()) return false;
        const auto *slot = m_activities->find(name->value);
        return slot && slot->second == i;
    };
    // Whether anything names the task to start it at all.
    PooledVector<char> named(size_t(n), 0);
    for (const TaskStart &s : m_taskStarts)
        named[size_t(s.task)] = 1;
    auto startsNowhere = [&](int task) {
        return !named[size_t(task)] && !(m_flags[size_t(task)] & StartOn);
    };

    for (int i = 0; i < n; ++i) {
        // A task outside the Body's own children is misplaced, an error of its own.
        const int p = m_parents[size_t(i)];
        if (!inPlot(i) || !isTask(i) || !startsNowhere(i) || !uniquelyNamed(i) || p < 0 ||
            m_kinds[size_t(p)] != ElementKind::Body)
            continue;
        const QString name = nameOf(i);
        add(Severity::Warning, nameSpan(i), QStringLiteral("unstarted-task"),
            QStringLiteral("nothing starts task '%1': name it in <Body startImmediately>, give "
                           "it a startOn, or start it with scene.startTask(\"%1\")")
                .arg(name));
    }

    for (int i = 0; i < n; ++i) {
        if (!inPlot(i) || !isPerception(i) || (m_flags[size_t(i)] & Referenced) ||
            !uniquelyNamed(i))
            continue;
        add(Severity::Warning, nameSpan(i), QStringLiteral("unused-perception"),
            QStringLiteral("perception '%1' starts nothing: no startOn or stopOn names it; "
                           "name it in the startOn of the task it should start")
                .arg(nameOf(i)));
    }

    for (const SyncLink &l : m_syncLinks) {
        if (isPerception(l.source) || runs[size_t(l.source)]) continue;
        const int task = taskOf(l.source);
        // Inside a task that nothing starts, the task's own warning says it all.
        if (task >= 0 && task == taskOf(l.element) && startsNowhere(task)) continue;
        const QString ref = m_doc.text.mid(l.ref->span.begin, l.ref->span.end - l.ref->span.begin);
        QString why;
        if (task < 0)
            why = QStringLiteral("'%1' never runs").arg(l.ref->name);
        else if (runs[size_t(task)])
            why = QStringLiteral("'%1' waits for a startOn that never happens").arg(l.ref->name);
        else if (task == l.source)
            why = startsNowhere(task)
                      ? QStringLiteral("nothing starts task '%1'").arg(l.ref->name)
                      : QStringLiteral("task '%1' never starts (what would start it never "
                                       "happens)")
                            .arg(l.ref->name);
        else
            why = QStringLiteral("'%1' is in task '%2', which %3")
                      .arg(l.ref->name, nameOf(task),
                           startsNowhere(task) ? QStringLiteral("nothing starts")
                                               : QStringLiteral("never starts"));
        Diagnostic &d = add(
            Severity::Warning, l.ref->span, QStringLiteral("unreachable-event"),
            QStringLiteral("'%1' never happens, so this %2 never fires: %3")
                .arg(ref, l.startOn ? QStringLiteral("startOn") : QStringLiteral("stopOn"), why));
        if (task >= 0 && task != l.source)
            related(d, nameSpan(task), QStringLiteral("task '%1'").arg(nameOf(task)));
    }
}

} // namespace mpml3d::detail
