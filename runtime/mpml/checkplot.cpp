// The validator's record of what it resolved, assembled into the plot.
#include "checker.h"

namespace mpml3d::detail {

Span Checker::unquoted(Span span) const
{
    const QString &t = m_doc.text;
    if (span.end - span.begin >= 2 && span.begin >= 0 && span.end <= t.size()) {
        const QChar first = t[span.begin], last = t[span.end - 1];
        if ((first == u'"' || first == u'\'') && last == first)
            return {span.begin + 1, span.end - 1};
    }
    return span;
}

void Checker::refer(Span span, plot::Target target, int index, int state)
{
    referAs(m_use, m_element, span, target, index, state);
}

void Checker::referAs(plot::Use use, int element, Span span, plot::Target target, int index,
                      int state)
{
    if (!m_record.on || span.end <= span.begin) return;
    m_record.references.push_back({span, target, index, state, element, use});
}

void Checker::unlinked(Span span, QStringView name, int resolved)
{
    if (m_record.on) m_record.unresolved.push_back({span, name, m_element, m_use, resolved});
}

plot::Link Checker::plotLink(int target, bool startOn, const EventRef &r, int source) const
{
    using plot::Link;
    Link l;
    l.kind = startOn ? Link::Kind::StartOn : Link::Kind::StopOn;
    l.target = target;
    l.source = source;
    l.point = m_kinds[size_t(source)] == lang::ElementKind::Perception ? Link::Point::Fires
              : r.point == EventRef::Point::End                        ? Link::Point::End
                                                                       : Link::Point::Begin;
    l.label = r.index;
    if (r.hasIndex() && r.isNumericIndex()) l.subaction = r.numericIndex() - 1;
    l.span = r.span;
    return l;
}

std::shared_ptr<const plot::Plot> Checker::plot(std::shared_ptr<const Document> document) const
{
    using lang::ElementKind;
    plot::Plot::Parts parts;
    // Entities and their managers: the scene first, then the declared ones.
    for (const auto &[name, info] : m_entities.items()) {
        plot::Entity e;
        e.name = name;
        e.type = info.type;
        e.element = info.element;
        e.manager = int(parts.entities.size());
        for (const auto &[stateName, state] : info.states.items())
            e.states.push_back({stateName, state.type, state.element, state.writable});
        if (info.element >= 0)
            for (int c : el(info.element).children) {
                const Element &child = el(c);
                if (const Attribute *n = child.attribute(u"name");
                    n && child.is(ElementKind::Property))
                    e.properties.emplace_back(n->value, child.text.trimmed());
            }
        parts.managers.push_back({name, int(parts.entities.size()), {}});
        parts.entities.push_back(std::move(e));
    }
    // Activities and perceptions of the body, in document order.
    const int n = int(m_doc.elements.size());
    std::vector<int> activityAt(size_t(n), -1);
    for (int i = 0; i < n; ++i) {
        if ((m_flags[size_t(i)] & (Activity | InBody)) != (Activity | InBody)) continue;
        const Element &e = el(i);
        const Attribute *name = e.attribute(u"name");
        if (m_kinds[size_t(i)] == ElementKind::Perception) {
            plot::Perception p;
            p.id = i;
            p.name = name ? name->value : QStringView();
            p.span = e.span;
            p.trigger = e.trigger;
            if (const Attribute *c = e.attribute(u"condition")) p.condition = c->condition;
            parts.perceptions.push_back(std::move(p));
            continue;
        }
        plot::Activity a;
        a.id = i;
        a.kind = m_kinds[size_t(i)];
        a.name = name ? name->value : QStringView();
        a.span = e.span;
        a.waitsForStart = m_flags[size_t(i)] & StartOn;
        a.command = e.command;
        if (a.kind == ElementKind::Task) {
            a.manager = 0; // the scene's, unless it names another
            if (const Attribute *p = e.attribute(u"priority"))
                a.priority = p->value.trimmed().toInt();
            if (const Attribute *r = e.attribute(u"resume"); r && r->value == u"restart")
                a.resume = plot::Resume::Restart;
        }
        if (const Attribute *c = e.attribute(u"condition")) a.condition = c->condition;
        if (const Attribute *w = e.attribute(u"weight")) a.weight = w->value.trimmed().toDouble();
        const int p = m_parents[size_t(i)];
        if (p >= 0 && activityAt[size_t(p)] >= 0) {
            a.parent = p;
            parts.activities[size_t(activityAt[size_t(p)])].children.push_back(i);
        }
        activityAt[size_t(i)] = int(parts.activities.size());
        parts.activities.push_back(std::move(a));
    }
    for (const auto &[element, spec] : m_record.commands)
        if (activityAt[size_t(element)] >= 0)
            parts.activities[size_t(activityAt[size_t(element)])].spec = spec;
    // The references, in document order; what they say of the activities they are in.
    parts.references.assign(m_record.references.begin(), m_record.references.end());
    std::stable_sort(parts.references.begin(), parts.references.end(),
                     [](const plot::Reference &x, const plot::Reference &y) {
                         return x.span.begin < y.span.begin;
                     });
    for (const plot::Reference &r : parts.references) {
        if (r.element < 0 || activityAt[size_t(r.element)] < 0) continue;
        plot::Activity &a = parts.activities[size_t(activityAt[size_t(r.element)])];
        if (r.use == plot::Use::Manager && a.kind == ElementKind::Task) a.manager = r.index;
        if (r.use == plot::Use::CommandEntity) a.entity = r.index;
        if (r.use == plot::Use::Argument && r.target == plot::Target::Activity && a.spec)
            a.task = r.index;
    }
    parts.unresolved.assign(m_record.unresolved.begin(), m_record.unresolved.end());
    std::stable_sort(parts.unresolved.begin(), parts.unresolved.end(),
                     [](const plot::Unresolved &x, const plot::Unresolved &y) {
                         return x.span.begin < y.span.begin;
                     });
    // What each perception reads: its trigger's state, then its condition's.
    for (plot::Perception &p : parts.perceptions) {
        auto read = [&p](const plot::Reference &r) {
            const std::pair<int, int> s{r.index, r.state};
            if (std::find(p.reads.begin(), p.reads.end(), s) == p.reads.end()) p.reads.push_back(s);
        };
        auto first =
            std::lower_bound(parts.references.begin(), parts.references.end(), p.span.begin,
                             [](const plot::Reference &r, int b) { return r.span.begin < b; });
        for (plot::Use use : {plot::Use::Trigger, plot::Use::Condition})
            for (auto it = first; it != parts.references.end() && it->span.begin < p.span.end; ++it)
                if (it->element == p.id && it->use == use && it->target == plot::Target::State)
                    read(*it);
    }
    // Tasks by manager, by priority (highest first), then in document order.
    for (const plot::Activity &a : parts.activities)
        if (a.kind == ElementKind::Task) parts.managers[size_t(a.manager)].tasks.push_back(a.id);
    for (plot::Manager &m : parts.managers)
        std::stable_sort(m.tasks.begin(), m.tasks.end(), [&](int x, int y) {
            return parts.activities[size_t(activityAt[size_t(x)])].priority >
                   parts.activities[size_t(activityAt[size_t(y)])].priority;
        });
    // startImmediately as written, then the other links by target: per target its startOn
    // links, then its stopOn links, each as written.
    parts.links.assign(m_record.links.begin(), m_record.links.end());
    std::stable_sort(parts.links.begin(), parts.links.end(),
                     [](const plot::Link &x, const plot::Link &y) {
                         using K = plot::Link::Kind;
                         if ((x.kind == K::StartImmediately) != (y.kind == K::StartImmediately))
                             return x.kind == K::StartImmediately;
                         if (x.target != y.target && x.kind != K::StartImmediately)
                             return x.target < y.target;
                         if (x.kind != y.kind) return x.kind < y.kind;
                         return x.span.begin < y.span.begin;
                     });
    for (int i = 0; i < n && parts.body < 0; ++i)
        if (m_kinds[size_t(i)] == ElementKind::Body) parts.body = i;
    return std::make_shared<const plot::Plot>(std::move(document), std::move(parts));
}

} // namespace mpml3d::detail
