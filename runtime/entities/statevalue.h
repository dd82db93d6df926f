#pragma once

#include "mpml/registry.h"
#include "mpml/script.h"

#include <QString>

namespace mpml3d {

/// The value of an entity state or state parameter: float, int, bool or string.
struct StateValue
{
    lang::StateType type = lang::StateType::String;
    double number = 0; ///< Float and Int (an Int holds a whole number)
    bool boolean = false;
    QString text;

    static StateValue fromNumber(double v, lang::StateType t = lang::StateType::Float)
    {
        StateValue s;
        s.type = t;
        s.number = t == lang::StateType::Int ? double(qint64(v)) : v;
        return s;
    }
    static StateValue fromBool(bool v)
    {
        StateValue s;
        s.type = lang::StateType::Bool;
        s.boolean = v;
        return s;
    }
    static StateValue fromText(QString v)
    {
        StateValue s;
        s.type = lang::StateType::String;
        s.text = std::move(v);
        return s;
    }
    /// A literal of the script language: a number, true/false, or text.
    static StateValue fromLiteral(const script::Value &v)
    {
        switch (v.kind) {
        case script::Value::Kind::Number:
            return fromNumber(v.number);
        case script::Value::Kind::Bool:
            return fromBool(v.boolean);
        default:
            return fromText(v.text.toString());
        }
    }
    /// Parses a StateParameter's initial value by its type ("0.3", "2", "true", "calm").
    static StateValue parse(lang::StateType t, QStringView text);

    bool isNumber() const { return type == lang::StateType::Float || type == lang::StateType::Int; }
    /// As the trace writes it: 0.3, 2, true, "calm" (JSON).
    QString toJson() const;

    friend bool operator==(const StateValue &a, const StateValue &b)
    {
        if (a.isNumber() && b.isNumber()) return a.number == b.number;
        if (a.type != b.type) return false;
        return a.type == lang::StateType::Bool ? a.boolean == b.boolean : a.text == b.text;
    }
};

} // namespace mpml3d
