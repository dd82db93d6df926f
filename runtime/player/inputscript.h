#pragma once

#include "mpml/diagnostic.h"
#include "mpml/document.h"

#include <QString>
#include <vector>

/// Simulated user input: a text file of timed state changes, one per line, that the
/// player feeds to the entities as if a person (or a recognizer) had produced them. The
/// IDE's input panel records and replays the same format.
///
///     # comments start with '#'
///     2.5  user.saysWord "tomorrow"
///     3.0  user.attention 0.2
///     4.25 user.emotion happy       # a bare word is text
///     5    user.interested true
namespace mpml3d::player {

/// A value as the input file gives it; the state's declared type decides int or float.
struct InputValue
{
    enum class Type { Number, Bool, String };
    Type type = Type::String;
    double number = 0;
    bool boolean = false;
    QString text;

    QString toString() const; ///< 0.2, true, "tomorrow"
    friend bool operator==(const InputValue &, const InputValue &) = default;
};

struct InputEvent
{
    double time = 0; ///< seconds from the start of the presentation
    QString entity;
    QString state;
    InputValue value;
    SourceRange range;                               ///< the line's content in the input file
    SourceRange entityRange, stateRange, valueRange; ///< where each part is written
    int line = 0;
    /// Not empty: the event fires this perception (by name) as if its condition became
    /// true, and sets no state (entity, state and value are empty). Given by
    /// Player::fireAtNextStep(), not by an input file.
    QString perception;
};

class InputScript
{
public:
    /// Parses an input file's text. Events come out sorted by time (lines with equal
    /// times keep their order); every problem is a diagnostic with line and column.
    static InputScript parse(const QString &text, const QString &fileName);
    /// Input files larger than this are refused (an error, too-large).
    static constexpr qint64 kMaxBytes = qint64(64) << 20;

    /// Reads and parses a file; an unreadable file, or one of more than kMaxBytes (also a
    /// device or an endless stream), gives one error.
    static InputScript parseFile(const QString &path);
    /// parseFile() and check() against `script` in one: the diagnostics of both go to
    /// `diagnostics`; false when there is an error among them.
    static bool loadChecked(const QString &path, const Document &script, InputScript &out,
                            Diagnostics &diagnostics);

    QString fileName;
    std::vector<InputEvent> events;
    Diagnostics diagnostics;

    /// Checks the events against a script: the entity is declared, the state exists for
    /// it (built-in or a StateParameter) and the value has the state's type.
    Diagnostics check(const Document &script,
                      const lang::Registry &registry = lang::Registry::builtin()) const;
};

} // namespace mpml3d::player
