// The validator's checks of references, commands, perceptions and conditions.
#include "behaviour.h"
#include "checker.h"
#include "speech/words.h"

namespace mpml3d::detail {

void Checker::checkElements(size_t from, size_t to)
{
    for (size_t i = from; i < to; ++i) {
        prefetch(i, to);
        const Element &e = m_doc.elements[i];
        // Its findings and those below have codes of their own, so that sorting puts
        // them in the order one walk after the other would.
        if (!(m_flags[i] & Unchecked)) checkElement(e);
        if (!e.spec) continue;
        m_element = int(i);
        for (const Attribute &a : e.attributes) {
            if (!a.spec) continue;
            if (a.eventRefs) {
                // Start links of activities in the body, for the cycle check.
                const bool inBody = (m_flags[i] & (Activity | InBody)) == (Activity | InBody);
                const bool startOn = a.isNamed(u"startOn");
                m_use = startOn ? plot::Use::StartOn : plot::Use::StopOn;
                for (const EventRef &r : *a.eventRefs) {
                    bool linkable = false;
                    const int source = checkEventRef(r, &linkable);
                    if (inBody && startOn && source >= 0 && !r.hasIndex())
                        m_startLinks.push_back({int(i), &r, source});
                    if (inBody && linkable) m_syncLinks.push_back({int(i), source, &r, startOn});
                    if (m_record.on && inBody && linkable)
                        m_record.links.push_back(plotLink(int(i), startOn, r, source));
                    else if (inBody && !linkable)
                        unlinked(r.span, r.name, source);
                    if (inBody && startOn && !linkable) m_flags[i] |= UnlinkedStart;
                    if (source >= 0) m_flags[size_t(source)] |= Referenced;
                }
            }
            if (a.names) {
                m_use = plot::Use::StartImmediately;
                checkTaskNames(*a.names);
            }
            if (a.spec->type == ValueType::ManagerRef && script::isName(a.value)) {
                if (const EntityInfo *manager = entity(a.value))
                    referAs(plot::Use::Manager, int(i), a.valueSpan, plot::Target::Manager,
                            manager->index);
                else
                    error(a.valueSpan, QStringLiteral("unresolved-reference"),
                          QStringLiteral("there is no entity '%1' to manage the task%2; use an "
                                         "entity name or 'scene'")
                              .arg(a.value, didYouMean(a.value, entityNames())));
            }
            if (a.condition) {
                m_use = plot::Use::Condition;
                const Type t = checkExpr(*a.condition, a.condition->root);
                if (t != Type::Bool && t != Type::Unknown)
                    error(a.condition->rootNode().span, QStringLiteral("type-mismatch"),
                          QStringLiteral("the condition is %1, not true/false; compare it, "
                                         "e.g. ... > 0.5")
                              .arg(typeWord(t)));
            }
            if ((a.spec->type == ValueType::Condition || a.spec->type == ValueType::Weight) &&
                e.spec->content != lang::Content::Trigger) {
                const Element *parent = e.parent >= 0 ? &el(e.parent) : nullptr;
                if (!parent || !parent->is(lang::ElementKind::Selected))
                    add(Severity::Warning, a.nameSpan, QStringLiteral("ineffective-attribute"),
                        QStringLiteral("'%1' only has an effect on children of <Selected>")
                            .arg(a.name));
            }
        }
        if (e.command && isInBody(int(i))) {
            const lang::CommandSpec *spec = checkCommand(e, *e.command);
            if (spec && isInstantLeaf(*spec, *e.command)) m_flags[i] |= InstantLeaf;
            if (spec && m_record.on) m_record.commands.emplace_back(int(i), spec);
        }
        if (e.is(lang::ElementKind::Perception)) {
            m_use = plot::Use::Trigger;
            if (e.trigger)
                checkTrigger(*e.trigger);
            else if (!e.hasNonBlankText() && !e.attribute(QStringLiteral("condition")))
                error(e.nameSpan, QStringLiteral("empty-perception"),
                      QStringLiteral("the perception has neither a trigger nor a condition; "
                                     "write e.g. onEvent(user, \"saysWord\", \"yes\")"));
        }
    }
}

void Checker::checkTaskNames(const QList<std::pair<QStringView, Span>> &names, bool stopping)
{
    for (const auto &[name, span] : names) {
        auto it = m_activities->find(name);
        if (it == m_activities->end()) {
            error(span, QStringLiteral("unresolved-reference"),
                  QStringLiteral("there is no task '%1'%2")
                      .arg(name, didYouMean(name, activityNames([](const Element &x) {
                                                return x.is(lang::ElementKind::Task);
                                            }))));
            unlinked(unquoted(span), name, -1);
            continue;
        }
        const lang::ElementKind kind = m_kinds[size_t(it->second)];
        m_flags[size_t(it->second)] |= Referenced;
        refer(unquoted(span),
              kind == lang::ElementKind::Perception ? plot::Target::Perception
                                                    : plot::Target::Activity,
              it->second);
        if (kind == lang::ElementKind::Task) {
            if (!stopping) m_taskStarts.push_back({m_element, it->second});
            if (m_record.on && m_use == plot::Use::StartImmediately)
                m_record.links.push_back({plot::Link::Kind::StartImmediately,
                                          it->second,
                                          m_element,
                                          plot::Link::Point::Begin,
                                          -1,
                                          {},
                                          span});
        } else {
            unlinked(unquoted(span), name, it->second);
            error(span, QStringLiteral("wrong-reference"),
                  QStringLiteral("'%1' is a <%2>; only tasks can be %3 here")
                      .arg(name, el(it->second).name,
                           stopping ? QStringLiteral("stopped") : QStringLiteral("started")));
        }
    }
}

int Checker::checkEventRef(const EventRef &r, bool *linkable)
{
    bool ignored = false;
    bool &ok = linkable ? *linkable : ignored;
    ok = false;
    auto it = m_activities->find(r.name);
    if (it == m_activities->end()) {
        error(r.nameSpan, QStringLiteral("unresolved-reference"),
              QStringLiteral("there is no activity or perception named '%1'%2")
                  .arg(r.name, didYouMean(r.name, activityNames())));
        return -1;
    }
    const int targetIndex = it->second;
    // The kinds are at hand; the element itself (far away in a large document) is read
    // only for a message or a subaction.
    const lang::ElementKind kind = m_kinds[size_t(targetIndex)];
    refer(r.nameSpan,
          kind == lang::ElementKind::Perception ? plot::Target::Perception : plot::Target::Activity,
          targetIndex);
    if (kind == lang::ElementKind::Perception) {
        if (r.hasIndex() || r.point != EventRef::Point::None)
            error(r.span, QStringLiteral("wrong-reference"),
                  QStringLiteral("'%1' is a perception: it fires, it has no begin, end or "
                                 "subactions; write just '%1'")
                      .arg(r.name));
        else
            ok = true;
        return targetIndex;
    }
    if (r.point == EventRef::Point::None) {
        error(r.span, QStringLiteral("wrong-reference"),
              QStringLiteral("'%1' is a <%2>; say which event: %1.begin or %1.end")
                  .arg(r.name, el(targetIndex).name));
        return targetIndex;
    }
    ok = !r.hasIndex();
    if (!r.hasIndex()) return targetIndex;
    const Element &target = el(targetIndex);
    const QStringView command = target.command ? target.command->name : QStringView();
    // What the command's actions have as subactions: its spec says (when the entity and
    // the command are known; otherwise their own diagnostics say what is wrong).
    const EntityInfo *owner = target.command ? entity(target.command->entity) : nullptr;
    const lang::CommandSpec *spec =
        owner && owner->type ? owner->type->command(target.command->name) : nullptr;
    if (target.command && !spec) return targetIndex;
    const lang::Subactions subactions = spec ? spec->behaviour.subactions : lang::Subactions::None;
    if (subactions == lang::Subactions::Words) {
        if (!r.isNumericIndex()) {
            error(r.indexSpan, QStringLiteral("invalid-subaction"),
                  QStringLiteral("the subactions of a speech action are its words, numbered "
                                 "from 1; '%1' is not a number")
                      .arg(r.index));
            return targetIndex;
        }
        const int index = r.numericIndex();
        const script::Command &c = *target.command;
        const QStringView text = c.args.empty() ? QStringView() : c.args.front().value.text;
        int &counted = m_wordCounts[size_t(targetIndex)];
        if (counted < 0) counted = int(speech::utteranceWordCount(text));
        const int words = counted;
        ok = index >= 1 && index <= words;
        if (!ok) {
            Diagnostic &d = error(r.indexSpan, QStringLiteral("invalid-subaction"),
                                  index < 1 ? QStringLiteral("words are numbered from 1")
                                            : QStringLiteral("'%1' says %2 word%3, so there is "
                                                             "no word %4")
                                                  .arg(r.name)
                                                  .arg(words)
                                                  .arg(words == 1 ? "" : "s")
                                                  .arg(index));
            if (!c.args.empty())
                related(d, c.args.front().value.span, QStringLiteral("the utterance"));
        }
    } else if (subactions == lang::Subactions::Phases) {
        if (r.isNumericIndex() && r.numericIndex() < 1) {
            error(r.indexSpan, QStringLiteral("invalid-subaction"),
                  QStringLiteral("gesture phases are numbered from 1"));
            return targetIndex;
        }
        const anim::GestureDefinition *verb = gestureOf(*target.command);
        ok = true; // without a catalog the phases are not known here; the player's body knows them
        if (!verb) return targetIndex;
        QStringList phases;
        for (const anim::Phase &p : gesturePhases(*entity(target.command->entity)->catalog, *verb))
            phases << QString::fromStdString(p.name);
        const QString gesture = QString::fromStdString(verb->name);
        ok = r.isNumericIndex() ? r.numericIndex() <= phases.size()
                                : phases.contains(r.index.toString());
        if (!ok)
            error(r.indexSpan, QStringLiteral("invalid-subaction"),
                  QStringLiteral("'%1' performs %2, whose phases are %3; there is no phase '%4'%5")
                      .arg(r.name, gesture, phases.join(", "), r.index,
                           r.isNumericIndex() ? QString() : didYouMean(r.index, phases)));
    } else {
        error(r.span, QStringLiteral("invalid-subaction"),
              QStringLiteral("only speech and gesture actions have subactions; '%1' is %2")
                  .arg(r.name, command.isEmpty() ? QStringLiteral("a <%1>").arg(target.name)
                                                 : QStringLiteral("a %1 action").arg(command)));
    }
    return targetIndex;
}

void Checker::quoteFix(Diagnostic &d, const Value &v)
{
    renameFix(d, QStringLiteral("Put quotes around %1").arg(v.text), {v.span},
              QStringLiteral("\"%1\"").arg(v.text));
}

const lang::CommandSpec *Checker::checkCommand(const Element &e, const script::Command &c)
{
    Q_UNUSED(e);
    const EntityInfo *target = entity(c.entity);
    m_use = plot::Use::CommandEntity;
    if (target) refer(c.entitySpan, plot::Target::Entity, target->index);
    m_use = plot::Use::Argument;
    if (!target) {
        error(c.entitySpan, QStringLiteral("unknown-entity"),
              QStringLiteral("there is no entity '%1'%2; declare it in <Entities>")
                  .arg(c.entity, didYouMean(c.entity, entityNames())));
        return nullptr;
    }
    if (!target->type) return nullptr; // its type is wrong; reported on the entity
    const lang::CommandSpec *spec = target->type->command(c.name);
    if (!spec) {
        QStringList names;
        for (const lang::CommandSpec &cs : target->type->commands)
            names << cs.name;
        const QString suggestion = closestMatch(c.name, names);
        Diagnostic &d = error(
            c.nameSpan, QStringLiteral("unknown-command"),
            QStringLiteral("%1 entities have no command '%2'%3")
                .arg(target->type->name, c.name,
                     suggestion.isEmpty()
                         ? QStringLiteral("; they have %1").arg(names.join(QStringLiteral(", ")))
                         : QStringLiteral(" (did you mean '%1'?)").arg(suggestion)));
        if (!suggestion.isEmpty())
            renameFix(d, QStringLiteral("Change to '%1'").arg(suggestion), {c.nameSpan},
                      suggestion);
        return nullptr;
    }
    QVarLengthArray<const script::Argument *, 8> positional;
    QVarLengthArray<QStringView, 8> seen;
    for (const script::Argument &a : c.args) {
        if (a.name.isEmpty()) {
            positional.append(&a);
            continue;
        }
        if (std::find(seen.begin(), seen.end(), QStringView(a.name)) != seen.end()) {
            error(a.nameSpan, QStringLiteral("wrong-arguments"),
                  QStringLiteral("'%1' is given twice").arg(a.name));
            continue;
        }
        seen.append(a.name);
        if (const lang::ArgSpec *opt = spec->option(a.name)) {
            checkArgument(*target, *spec, *opt, a.value);
        } else if (spec->adverbArgs) {
            if (a.value.kind != Value::Kind::Number)
                error(a.value.span, QStringLiteral("wrong-arguments"),
                      QStringLiteral("the adverb '%1' takes a number").arg(a.name));
        } else {
            QStringList names;
            for (const lang::ArgSpec &o : spec->options)
                names << o.name;
            error(a.nameSpan, QStringLiteral("wrong-arguments"),
                  QStringLiteral("%1 has no named argument '%2'%3: %4")
                      .arg(c.name, a.name, didYouMean(a.name, names), spec->signature()));
        }
    }
    qsizetype required = 0;
    for (const lang::ArgSpec &s : spec->args)
        required += s.optional ? 0 : 1;
    if (positional.size() > spec->args.size()) {
        const script::Argument *extra = positional[spec->args.size()];
        error({extra->span.begin, positional.last()->span.end}, QStringLiteral("wrong-arguments"),
              QStringLiteral("%1 takes %2 argument%3: %4")
                  .arg(c.name)
                  .arg(spec->args.size())
                  .arg(spec->args.size() == 1 ? "" : "s")
                  .arg(spec->signature()));
    } else if (positional.size() < required) {
        const lang::ArgSpec &missing = spec->args[positional.size()];
        error(c.argsSpan, QStringLiteral("wrong-arguments"),
              QStringLiteral("%1 needs its '%2' argument: %3")
                  .arg(c.name, missing.name, spec->signature()));
    }
    for (qsizetype i = 0; i < std::min(positional.size(), spec->args.size()); ++i)
        checkArgument(*target, *spec, spec->args[i], positional[i]->value);

    if (spec->behaviour.check) {
        // The checks the command's spec asks for, of this command.
        class Checks final : public lang::CommandChecks
        {
        public:
            Checks(Checker &checker, const EntityInfo &target, const script::Command &command,
                   const QVarLengthArray<const script::Argument *, 8> &positional)
                : m_checker(checker), m_target(target), m_command(command), m_positional(positional)
            {
            }
            void gestureAdverbs() override { m_checker.checkGestureArguments(m_target, m_command); }
            void stateAssignment() override
            {
                if (m_positional.size() >= 2)
                    m_checker.checkSetState(m_target, m_command, *m_positional[0], *m_positional[1],
                                            m_positional.size() >= 3 ? m_positional[2] : nullptr);
            }

        private:
            Checker &m_checker;
            const EntityInfo &m_target;
            const script::Command &m_command;
            const QVarLengthArray<const script::Argument *, 8> &m_positional;
        } checks(*this, *target, c, positional);
        spec->behaviour.check(checks, c);
    }
    return spec;
}

void Checker::checkArgument(const EntityInfo &target, const lang::CommandSpec &cmd,
                            const lang::ArgSpec &spec, const Value &v)
{
    const bool identifier = v.kind == Value::Kind::Identifier;
    auto wrong = [&](const QString &what) -> Diagnostic & {
        return error(
            v.span, QStringLiteral("wrong-arguments"),
            QStringLiteral("the '%1' argument of %2 must be %3").arg(spec.name, cmd.name, what));
    };
    switch (spec.type) {
    case ArgType::String:
    case ArgType::GestureRef:
        if (v.kind != Value::Kind::String) {
            Diagnostic &d = wrong(QStringLiteral("a string in quotes"));
            if (identifier) quoteFix(d, v);
        } else if (spec.type == ArgType::GestureRef && target.catalog && !target.gesture(v.text)) {
            const QStringList gestures = target.gestureNames();
            Diagnostic &d =
                error(v.span, QStringLiteral("unknown-gesture"),
                      QStringLiteral("%1's character '%2' has no gesture '%3'%4; it has %5")
                          .arg(target.name, target.characterName, v.text,
                               didYouMean(v.text, gestures), gestures.join(", ")));
            if (const QString best = closestMatch(v.text, gestures); !best.isEmpty())
                renameFix(d, QStringLiteral("Change to '%1'").arg(best), {v.span},
                          QStringLiteral("\"%1\"").arg(best));
        } else if (!spec.enumValues.isEmpty() && !spec.enumValues.contains(v.text)) {
            wrong(QStringLiteral("one of %1%2")
                      .arg(spec.enumValues.join(QStringLiteral(", ")),
                           didYouMean(v.text, spec.enumValues)));
        }
        break;
    case ArgType::Number:
        if (v.kind != Value::Kind::Number)
            wrong(QStringLiteral("a number"));
        else if (spec.name == u"seconds" && v.number < 0)
            wrong(QStringLiteral("0 or more seconds"));
        break;
    case ArgType::Bool:
        if (v.kind != Value::Kind::Bool) wrong(QStringLiteral("true or false"));
        break;
    case ArgType::Any:
        if (identifier) {
            Diagnostic &d = wrong(QStringLiteral("a string, a number, true or false"));
            quoteFix(d, v);
        }
        break;
    case ArgType::EntityRef:
        if (v.kind != Value::Kind::String && !identifier) {
            wrong(QStringLiteral("an entity name"));
        } else if (const EntityInfo *named = entity(v.text)) {
            refer(unquoted(v.span), plot::Target::Entity, named->index);
        } else if (v.text != u"camera") {
            error(v.span, QStringLiteral("unknown-entity"),
                  QStringLiteral("there is no entity '%1'%2; name an entity or 'camera'")
                      .arg(v.text, didYouMean(v.text, entityNames() << QStringLiteral("camera"))));
        }
        break;
    case ArgType::TaskRef:
        if (v.kind != Value::Kind::String && !identifier)
            wrong(QStringLiteral("a task name"));
        else
            checkTaskNames({{v.text, v.span}}, cmd.behaviour.task == lang::TaskChange::Stop);
        break;
    case ArgType::StateRef:
        if (v.kind != Value::Kind::String) {
            Diagnostic &d = wrong(QStringLiteral("a state name in quotes"));
            if (identifier) quoteFix(d, v);
        } else if (const StateInfo *state = target.states.find(v.text)) {
            refer(unquoted(v.span), plot::Target::State, target.index, state->index);
        } else {
            error(v.span, QStringLiteral("unknown-state"),
                  QStringLiteral("%1 has no state '%2'%3")
                      .arg(target.name, v.text, didYouMean(v.text, target.states.keys())));
        }
        break;
    }
}

void Checker::checkSetState(const EntityInfo &target, const script::Command &c,
                            const script::Argument &name, const script::Argument &value,
                            const script::Argument *seconds)
{
    Q_UNUSED(c);
    const StateInfo *it = target.states.find(name.value.text);
    if (!it || name.value.kind != Value::Kind::String) return;
    if (it->element < 0 && !it->writable && target.type->name != u"user") {
        error(name.value.span, QStringLiteral("read-only-state"),
              QStringLiteral("'%1' is a built-in state of %2 entities that the player "
                             "keeps; declare a StateParameter to set your own")
                  .arg(name.value.text, target.type->name));
        return;
    }
    const Type expected = stateValueType(it->type);
    const Type given = literalType(value.value);
    if (given != Type::Unknown && given != expected)
        error(value.value.span, QStringLiteral("type-mismatch"),
              QStringLiteral("'%1' is a %2 parameter; the value must be %3")
                  .arg(name.value.text, lang::stateTypeName(it->type), typeWord(expected)));
    else if (it->type == StateType::Int && given == Type::Number &&
             value.value.number != std::floor(value.value.number))
        error(value.value.span, QStringLiteral("type-mismatch"),
              QStringLiteral("'%1' is an int parameter; the value must be a whole number")
                  .arg(name.value.text));
    if (seconds && seconds->value.kind == Value::Kind::Number && seconds->value.number > 0 &&
        expected != Type::Number)
        error(seconds->value.span, QStringLiteral("type-mismatch"),
              QStringLiteral("only numeric parameters can ramp over time; '%1' is %2")
                  .arg(name.value.text, typeWord(expected)));
}

const StateInfo *Checker::resolveState(QStringView entityName, Span entitySpan, QStringView state,
                                       Span stateSpan)
{
    const EntityInfo *ent = entity(entityName);
    if (!ent) {
        error(entitySpan, QStringLiteral("unknown-entity"),
              QStringLiteral("there is no entity '%1'%2")
                  .arg(entityName, didYouMean(entityName, entityNames())));
        return nullptr;
    }
    refer(unquoted(entitySpan), plot::Target::Entity, ent->index);
    if (!ent->type) return nullptr;
    const StateInfo *it = ent->states.find(state);
    if (it) refer(unquoted(stateSpan), plot::Target::State, ent->index, it->index);
    if (!it) {
        QStringList names = ent->states.keys();
        names.sort();
        error(stateSpan, QStringLiteral("unknown-state"),
              QStringLiteral("%1 has no state '%2'%3%4")
                  .arg(entityName, state, didYouMean(state, names),
                       names.isEmpty() ? QString()
                                       : QStringLiteral("; its states are %1")
                                             .arg(names.join(QStringLiteral(", ")))));
        return nullptr;
    }
    return it;
}

void Checker::checkTrigger(const script::Trigger &t)
{
    if (t.entity.kind != Value::Kind::Identifier && t.entity.kind != Value::Kind::String) {
        error(t.entity.span, QStringLiteral("wrong-arguments"),
              QStringLiteral("the first argument names the entity to watch"));
        return;
    }
    if (t.state.kind != Value::Kind::String && t.state.kind != Value::Kind::Identifier) {
        error(t.state.span, QStringLiteral("wrong-arguments"),
              QStringLiteral("the second argument names the state to watch, in quotes"));
        return;
    }
    const StateInfo *s = resolveState(t.entity.text, t.entity.span, t.state.text, t.state.span);
    if (!s || t.kind != script::Trigger::Kind::OnEvent) return;
    const Type expected = stateValueType(s->type);
    const Type given = literalType(t.value);
    if (t.value.kind == Value::Kind::Identifier && expected == Type::String) {
        Diagnostic &d =
            error(t.value.span, QStringLiteral("type-mismatch"),
                  QStringLiteral("'%1' holds text; write the value in quotes").arg(t.state.text));
        quoteFix(d, t.value);
    } else if (given != expected) {
        error(t.value.span, QStringLiteral("type-mismatch"),
              QStringLiteral("'%1' holds %2, so it never equals %3")
                  .arg(t.state.text, typeWord(expected), t.value.display()));
    }
}

Type Checker::checkExpr(const script::ExprTree &tree, int index)
{
    const Expr &e = tree.node(index);
    auto operands = [&] {
        QVarLengthArray<int, 2> ops;
        if (e.lhs >= 0) ops.append(e.lhs);
        if (e.rhs >= 0) ops.append(e.rhs);
        return ops;
    };
    switch (e.op) {
    case Expr::Op::Literal:
        return literalType(e.literal);
    case Expr::Op::State: {
        const StateInfo *s = resolveState(e.entity, e.entitySpan, e.state, e.stateSpan);
        return s ? stateValueType(s->type) : Type::Unknown;
    }
    case Expr::Op::Not:
    case Expr::Op::And:
    case Expr::Op::Or: {
        for (int operand : operands()) {
            const Type t = checkExpr(tree, operand);
            if (t != Type::Bool && t != Type::Unknown)
                error(tree.node(operand).span, QStringLiteral("type-mismatch"),
                      QStringLiteral("'%1' needs true/false, but this is %2")
                          .arg(e.op == Expr::Op::Not ? QStringLiteral("not") : opSymbol(e.op),
                               typeWord(t)));
        }
        return Type::Bool;
    }
    case Expr::Op::Neg:
    case Expr::Op::Add:
    case Expr::Op::Sub:
    case Expr::Op::Mul:
    case Expr::Op::Div:
    case Expr::Op::Mod:
    case Expr::Op::Lt:
    case Expr::Op::Le:
    case Expr::Op::Gt:
    case Expr::Op::Ge: {
        for (int operand : operands()) {
            const Type t = checkExpr(tree, operand);
            if (t != Type::Number && t != Type::Unknown)
                error(tree.node(operand).span, QStringLiteral("type-mismatch"),
                      QStringLiteral("'%1' needs numbers, but this is %2")
                          .arg(script::opSymbol(e.op), typeWord(t)));
        }
        const bool comparison = e.op == Expr::Op::Lt || e.op == Expr::Op::Le ||
                                e.op == Expr::Op::Gt || e.op == Expr::Op::Ge;
        return comparison ? Type::Bool : Type::Number;
    }
    case Expr::Op::Eq:
    case Expr::Op::Ne: {
        const Type a = checkExpr(tree, e.lhs);
        const Type b = checkExpr(tree, e.rhs);
        if (a != Type::Unknown && b != Type::Unknown && a != b)
            error(e.span, QStringLiteral("type-mismatch"),
                  QStringLiteral("this compares %1 with %2, which are never equal")
                      .arg(typeWord(a), typeWord(b)));
        return Type::Bool;
    }
    }
    return Type::Unknown;
}

const anim::GestureDefinition *Checker::gestureOf(const script::Command &c) const
{
    const EntityInfo *target = entity(c.entity);
    if (!target || c.args.empty() || !c.args.front().name.isEmpty()) return nullptr;
    return target->gesture(c.args.front().value.text);
}

void Checker::checkGestureArguments(const EntityInfo &target, const script::Command &c)
{
    const anim::GestureDefinition *verb = gestureOf(c);
    if (!verb) return;
    const auto &dims = verb->adverbs;
    QStringList adverbs;
    for (const anim::AdverbDimension &d : dims)
        adverbs << QString::fromStdString(d.name);
    for (const script::Argument &a : c.args) {
        if (a.name.isEmpty() || a.name == u"interrupt" || a.name == u"repeat" ||
            a.name == u"variant")
            continue;
        const qsizetype d = adverbs.indexOf(a.name.toString());
        if (d < 0) {
            error(a.nameSpan, QStringLiteral("unknown-adverb"),
                  QStringLiteral("gesture '%1' of %2 has no adverb '%3'%4; %5")
                      .arg(QString::fromStdString(verb->name), target.name, a.name,
                           didYouMean(a.name, adverbs),
                           adverbs.isEmpty() ? QStringLiteral("it has none")
                                             : QStringLiteral("it has ") + adverbs.join(", ")));
        } else if (a.value.kind == Value::Kind::Number &&
                   (a.value.number < dims[size_t(d)].min || a.value.number > dims[size_t(d)].max)) {
            add(Severity::Warning, a.value.span, QStringLiteral("adverb-range"),
                QStringLiteral(
                    "adverb '%1' of '%2' ranges over [%3, %4]; %5 is clamped to the nearer end")
                    .arg(a.name, QString::fromStdString(verb->name))
                    .arg(double(dims[size_t(d)].min))
                    .arg(double(dims[size_t(d)].max))
                    .arg(a.value.number));
        }
    }
}

} // namespace mpml3d::detail
