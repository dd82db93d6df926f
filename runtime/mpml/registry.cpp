#include "registry.h"

namespace mpml3d::lang {

QString channelName(Channel c)
{
    switch (c) {
    case Channel::Speech:
        return QStringLiteral("speech");
    case Channel::Gesture:
        return QStringLiteral("gesture");
    case Channel::Gaze:
        return QStringLiteral("gaze");
    case Channel::Text:
        return QStringLiteral("text");
    case Channel::State:
        return QStringLiteral("state");
    case Channel::Scene:
        return QStringLiteral("scene");
    case Channel::Wait:
        return QStringLiteral("wait");
    }
    return {};
}

QString valueTypeName(ValueType t)
{
    switch (t) {
    case ValueType::String:
        return QStringLiteral("string");
    case ValueType::Name:
        return QStringLiteral("name");
    case ValueType::Integer:
        return QStringLiteral("integer");
    case ValueType::Number:
        return QStringLiteral("number");
    case ValueType::Weight:
        return QStringLiteral("weight");
    case ValueType::Bool:
        return QStringLiteral("boolean");
    case ValueType::Vector3:
        return QStringLiteral("vector");
    case ValueType::Enum:
        return QStringLiteral("enum");
    case ValueType::EntityRef:
        return QStringLiteral("entity");
    case ValueType::ManagerRef:
        return QStringLiteral("manager");
    case ValueType::TaskRefList:
        return QStringLiteral("task list");
    case ValueType::EventRefList:
        return QStringLiteral("event list");
    case ValueType::Condition:
        return QStringLiteral("condition");
    case ValueType::StateValue:
        return QStringLiteral("value");
    }
    return {};
}

QString stateTypeName(StateType t)
{
    switch (t) {
    case StateType::Float:
        return QStringLiteral("float");
    case StateType::Int:
        return QStringLiteral("int");
    case StateType::Bool:
        return QStringLiteral("bool");
    case StateType::String:
        return QStringLiteral("string");
    }
    return {};
}

QString argTypeName(ArgType t)
{
    switch (t) {
    case ArgType::String:
        return QStringLiteral("string");
    case ArgType::Number:
        return QStringLiteral("number");
    case ArgType::Bool:
        return QStringLiteral("boolean");
    case ArgType::Any:
        return QStringLiteral("value");
    case ArgType::EntityRef:
        return QStringLiteral("entity");
    case ArgType::TaskRef:
        return QStringLiteral("task");
    case ArgType::StateRef:
        return QStringLiteral("state");
    case ArgType::GestureRef:
        return QStringLiteral("gesture");
    }
    return {};
}

template<typename T> static const T *findByName(const QList<T> &list, QStringView name)
{
    for (const T &item : list)
        if (sameName(item.name, name)) return &item;
    return nullptr;
}

const AttributeSpec *ElementSpec::attribute(QStringView n) const
{
    return findByName(attributes, n);
}
const ArgSpec *CommandSpec::option(QStringView n) const
{
    return findByName(options, n);
}
const CommandSpec *EntityTypeSpec::command(QStringView n) const
{
    return findByName(commands, n);
}
const StateSpec *EntityTypeSpec::state(QStringView n) const
{
    return findByName(states, n);
}
const PropertySpec *EntityTypeSpec::property(QStringView n) const
{
    return findByName(properties, n);
}
const ElementSpec *Registry::element(QStringView n) const
{
    return findByName(m_elements, n);
}
const EntityTypeSpec *Registry::entityType(QStringView n) const
{
    return findByName(m_entityTypes, n);
}

QString CommandSpec::signature() const
{
    QStringList parts;
    for (const ArgSpec &a : args)
        parts << (a.optional ? QStringLiteral("[%1]").arg(a.name) : a.name);
    for (const ArgSpec &o : options)
        parts << QStringLiteral("%1=%2").arg(o.name, argTypeName(o.type));
    if (adverbArgs) parts << QStringLiteral("adverb=value...");
    return QStringLiteral("%1(%2)").arg(name, parts.join(QStringLiteral(", ")));
}

namespace {

ElementKind kindNamed(QStringView n)
{
    static const std::pair<const char16_t *, ElementKind> kinds[] = {
        {u"MPML3D", ElementKind::MPML3D},
        {u"Head", ElementKind::Head},
        {u"Title", ElementKind::Title},
        {u"Camera", ElementKind::Camera},
        {u"Entities", ElementKind::Entities},
        {u"Entity", ElementKind::Entity},
        {u"Property", ElementKind::Property},
        {u"StateParameter", ElementKind::StateParameter},
        {u"AdverbBinding", ElementKind::AdverbBinding},
        {u"Body", ElementKind::Body},
        {u"Task", ElementKind::Task},
        {u"Perception", ElementKind::Perception},
        {u"Action", ElementKind::Action},
        {u"Parallel", ElementKind::Parallel},
        {u"Sequential", ElementKind::Sequential},
        {u"Selected", ElementKind::Selected},
    };
    for (const auto &[name, kind] : kinds)
        if (n == QStringView(name)) return kind;
    return ElementKind::Unknown;
}

} // namespace

static_assert(int(ElementKind::Selected) < 32, "ElementSpec::childKinds holds one bit per kind");

bool ElementSpec::allowsChild(const ElementSpec &child) const
{
    if (child.kind != ElementKind::Unknown && !unknownChildren)
        return childKinds & (1u << unsigned(child.kind));
    return children.contains(child.name);
}

void Registry::addElement(ElementSpec spec)
{
    spec.kind = kindNamed(spec.name);
    spec.childKinds = 0;
    spec.unknownChildren = false;
    for (const QString &child : spec.children) {
        const ElementKind kind = kindNamed(child);
        if (kind == ElementKind::Unknown)
            spec.unknownChildren = true;
        else
            spec.childKinds |= 1u << unsigned(kind);
    }
    m_elements.append(std::move(spec));
}

QStringList Registry::elementNames() const
{
    QStringList names;
    for (const ElementSpec &e : m_elements)
        names << e.name;
    return names;
}

} // namespace mpml3d::lang
