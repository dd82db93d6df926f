#pragma once

// What a command does, beside what it takes: the interfaces its hooks work through. The
// registry names a command's hooks (CommandSpec::behaviour); the validator implements
// CommandChecks and the player ActionHost, so that the registry depends on neither.

#include <QStringView>

namespace mpml3d::script {
struct Command;
struct Value;
} // namespace mpml3d::script

namespace mpml3d::lang {

/// What a command's check hook may ask of the validator, beyond the checks of each
/// argument against its ArgSpec, for the command being checked.
class CommandChecks
{
public:
    /// The named arguments that are not options: adverbs of the gesture its first argument
    /// names, against the entity's gesture catalog (when it has one).
    virtual void gestureAdverbs() = 0;
    /// The value (and the ramp's seconds) against the type of the state its first argument
    /// names, and whether scripts may set that state.
    virtual void stateAssignment() = 0;

protected:
    ~CommandChecks() = default;
};

/// What a command's start hook may ask of the player, for the action that begins (its
/// action.begin is out, its begin links have fired). Each action ends once: by end(),
/// when endAfter()'s time comes, or when what a call started (speech, a ramp) is done.
class ActionHost
{
public:
    /// The action ends `seconds` after now, unless it is stopped first.
    virtual void endAfter(double seconds) = 0;
    /// The action ends now.
    virtual void end() = 0;
    /// Says the text with the entity's voice; the words are subactions, `saysWord` and
    /// `speaking` follow them, and the action ends when the text is said.
    virtual void speak(QStringView text) = 0;
    /// Performs the command's gesture on an entity without a body, at fixed timings; its
    /// phases are subactions. A command whose behaviour holds takes it as a posture.
    virtual void gesture() = 0;
    /// Turns the entity's eyes and head toward the target (an entity, `camera`; empty:
    /// ahead again) and sets its `gazeTarget`.
    virtual void look(QStringView target) = 0;
    /// Interrupts the entity's running gesture.
    virtual void stopGestures() = 0;
    /// Sets the entity's state `name` to `value`, at once or as a ramp over `seconds`, and
    /// ends the action when it is set.
    virtual void setState(const script::Value *name, const script::Value *value,
                          double seconds) = 0;
    /// Starts or stops (CommandBehaviour::task) the task the command names once the action
    /// has ended.
    virtual void changeTask() = 0;

protected:
    ~ActionHost() = default;
};

} // namespace mpml3d::lang
