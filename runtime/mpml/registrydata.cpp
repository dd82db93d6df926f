// The MPML3D dialect of this player: every element, attribute, entity type, command,
// property and built-in state, with the documentation the language reference prints.
#include "registry.h"

#include "behaviour.h"
#include "script.h"

#include <algorithm>

namespace mpml3d::lang {

namespace {

AttributeSpec attr(QString name, ValueType type, QString doc, bool required = false,
                   QString def = {}, QStringList values = {})
{
    return {std::move(name), type, required, std::move(def), std::move(values), std::move(doc)};
}

QList<AttributeSpec> activityAttributes()
{
    return {
        attr("name", ValueType::Name,
             "Names the activity so that sync references (`name.begin`, `name[2].end`) can "
             "refer to it. Activity names are unique in a document."),
        attr("startOn", ValueType::EventRefList,
             "Waits for an event instead of starting with its container: a sync reference "
             "(`q.end`, `q[4].begin`, `g[stroke].begin`) or a perception name. Several "
             "references separated by commas: whichever happens first."),
        attr("stopOn", ValueType::EventRefList,
             "Stops the activity when the event happens (same forms as `startOn`)."),
        attr("condition", ValueType::Condition,
             "Inside `Selected`: the child may be chosen only while the condition holds; the "
             "first child whose condition holds is chosen."),
        attr("weight", ValueType::Weight,
             "Inside `Selected`: the relative chance of being chosen among the children "
             "without a condition (seeded random generator). Default 1."),
    };
}

const QStringList kActions = {"Action", "Parallel", "Sequential", "Selected"};

ArgSpec arg(QString name, ArgType type, QString doc, bool optional = false, QString def = {})
{
    return {std::move(name), type, optional, std::move(def), std::move(doc), {}};
}

// ---- behaviour ---------------------------------------------------------------------------

/// The command's positional argument i, null when it is not given.
const script::Value *positional(const script::Command &c, int i)
{
    int k = 0;
    for (const script::Argument &a : c.args)
        if (a.name.isEmpty() && k++ == i) return &a.value;
    return nullptr;
}

QStringView textArgument(const script::Command &c, int i)
{
    const script::Value *v = positional(c, i);
    return v ? v->text : QStringView();
}

/// How long a gaze turn takes.
constexpr double kGazeTurnSeconds = 0.4;

CommandBehaviour onChannel(Channel channel, Subactions subactions,
                           void (*start)(ActionHost &, const script::Command &),
                           void (*check)(CommandChecks &, const script::Command &) = nullptr)
{
    return {channel, true, subactions, check, start};
}

CommandBehaviour atOnce(Channel channel, void (*start)(ActionHost &, const script::Command &),
                        void (*check)(CommandChecks &, const script::Command &) = nullptr)
{
    return {channel, false, Subactions::None, check, start};
}

void checkGesture(CommandChecks &checks, const script::Command &)
{
    checks.gestureAdverbs();
}

/// A gesture (or, holding, a posture) of the entity's catalog on its gesture channel.
CommandBehaviour gestureBehaviour(bool holds)
{
    CommandBehaviour b = onChannel(
        Channel::Gesture, Subactions::Phases,
        [](ActionHost &host, const script::Command &) { host.gesture(); }, checkGesture);
    b.holds = holds;
    return b;
}

/// Starts or stops the task the command names, on the scene.
CommandBehaviour taskBehaviour(TaskChange change)
{
    CommandBehaviour b = atOnce(
        Channel::Scene, [](ActionHost &host, const script::Command &) { host.changeTask(); });
    b.task = change;
    return b;
}

CommandSpec setStateParameterCommand()
{
    return {"setStateParameter",
            {arg("name", ArgType::StateRef, "The state parameter to change."),
             arg("value", ArgType::Any, "The new value; its type must match the parameter's."),
             arg("seconds", ArgType::Number,
                 "Ramp linearly from the current value to the new one over this many seconds "
                 "(numeric parameters only). Default 0: change at once.",
                 true, "0")},
            {},
            false,
            true,
            "Changes one of the entity's state parameters, at once or as a linear ramp. "
            "Perceptions that read the parameter react to every change.",
            "yuki.setStateParameter(\"arousal\", 0.9, 2.0)",
            atOnce(
                Channel::State,
                [](ActionHost &host, const script::Command &c) {
                    const script::Value *seconds = positional(c, 2);
                    host.setState(positional(c, 0), positional(c, 1),
                                  seconds ? seconds->number : 0);
                },
                [](CommandChecks &checks, const script::Command &) { checks.stateAssignment(); })};
}

CommandSpec waitCommand()
{
    return {"wait",
            {arg("seconds", ArgType::Number, "How long to wait.")},
            {},
            false,
            false,
            "Does nothing for a while: a pause in a sequence.",
            "yuki.wait(1.5)",
            atOnce(Channel::Wait, [](ActionHost &host, const script::Command &c) {
                const script::Value *seconds = positional(c, 0);
                host.endAfter(seconds ? std::max(0.0, seconds->number) : 0.0);
            })};
}

QList<PropertySpec> placementProperties()
{
    return {
        {"position", ValueType::Vector3, "Where the entity stands, in metres (x y z; y is up).",
         "-0.6 0 0"},
        {"rotation", ValueType::Number,
         "The entity's heading in degrees about the vertical axis; 0 faces the camera.", "30"},
        {"scale", ValueType::Number, "A uniform scale factor. Default 1.", "1"},
    };
}

} // namespace

static Registry makeBuiltin()
{
    Registry r;

    // ---- elements -------------------------------------------------------------------
    r.addElement({"MPML3D",
                  "The document element of an MPML3D presentation.",
                  Content::None,
                  {attr("version", ValueType::String, "The dialect version; this player reads 1.0.",
                        false, "1.0")},
                  {"Head", "Body"},
                  false,
                  "<MPML3D version=\"1.0\">\n  <Head>...</Head>\n  <Body>...</Body>\n</MPML3D>"});
    r.addElement({"Head",
                  "The static description of the scene: its title and its entities.",
                  Content::None,
                  {},
                  {"Title", "Camera", "Entities"},
                  false,
                  "<Head>\n  <Title>Yuki and Ken</Title>\n  <Entities>...</Entities>\n</Head>"});
    r.addElement(
        {"Camera",
         "Where the viewer sits: the player's initial view (R in the viewport returns to it) "
         "and the point `gaze(camera)` looks at. Without it the view frames the scene and the "
         "viewer sits 3.5 m in front of it at eye height.",
         Content::None,
         {attr("position", ValueType::Vector3, "The viewer's eye, in metres (x y z; y is up).",
               true),
          attr("target", ValueType::Vector3, "The point the view is centred on.", false, "0 1.1 0"),
          attr("fov", ValueType::Number, "The vertical field of view in degrees (10 to 120).",
               false, "30")},
         {},
         false,
         "<Camera position=\"0.4 1.55 2.8\" target=\"0 1.3 0\" fov=\"30\"/>"});
    r.addElement({"Title",
                  "The presentation's title, shown by the player.",
                  Content::Text,
                  {},
                  {},
                  false,
                  "<Title>Yuki and Ken</Title>"});
    r.addElement(
        {"Entities",
         "The entities of the scene: agents, the user and objects.",
         Content::None,
         {},
         {"Entity"},
         false,
         "<Entities>\n  <Entity type=\"human\" name=\"yuki\" resourcePath=\"mannequin\"/>\n"
         "  <Entity type=\"user\" name=\"user\"/>\n</Entities>"});
    r.addElement(
        {"Entity",
         "An entity of the scene. Its type decides which commands it accepts and which "
         "built-in states it has; its name is how commands and perceptions refer to it.",
         Content::None,
         {attr("type", ValueType::Enum, "The entity type.", true, {}, {"human", "user", "object"}),
          attr("name", ValueType::Name, "The entity's name, unique in the document.", true),
          attr("resourcePath", ValueType::String,
               "For humans: the character folder (model, meshes, animations, gesture catalog), "
               "looked up beside the script and then in the player's resources/characters. "
               "When it cannot be found the default character stands in for playback, and "
               "the gestures the script gives the entity are not checked. Characters are "
               "loaded only from the script's folder (and below) and the shipped characters: "
               "a path that leads elsewhere (`../`, an absolute path, a symlink) is refused, "
               "one that leaves the script's folder for the shipped characters is a warning "
               "that says where it points. The files a character names (meshes, model, "
               "animations) must lie in its own folder. A `resourcePath` Property overrides "
               "the attribute.")},
         {"Property", "StateParameter", "AdverbBinding"},
         false,
         "<Entity type=\"human\" name=\"yuki\" resourcePath=\"mannequin\">\n"
         "  <Property name=\"voice\">en+f3</Property>\n"
         "  <Property name=\"position\">-0.6 0 0</Property>\n</Entity>"});
    r.addElement({"Property",
                  "A player-specific setting of an entity. The known properties of each entity "
                  "type are checked; other names are accepted and noted.",
                  Content::Text,
                  {attr("name", ValueType::Name, "The property name.", true)},
                  {},
                  false,
                  "<Property name=\"voice\">en+f3</Property>"});
    r.addElement({"StateParameter",
                  "Declares an author-defined state of the entity (thesis 4.4): a personality "
                  "trait, a mood, a counter. Perceptions and conditions read it; "
                  "`setStateParameter` changes it.",
                  Content::None,
                  {attr("name", ValueType::Name, "The parameter name, unique per entity.", true),
                   attr("type", ValueType::Enum, "The value type.", true, {},
                        {"float", "int", "bool", "string"}),
                   attr("value", ValueType::StateValue, "The initial value.", true)},
                  {},
                  false,
                  "<StateParameter name=\"extraversion\" type=\"float\" value=\"0.8\"/>"});
    r.addElement(
        {"AdverbBinding",
         "Wires a numeric state parameter to an adverb of a gesture (thesis 4.4): while "
         "the gesture plays, the adverb follows the parameter.",
         Content::None,
         {attr("parameter", ValueType::Name, "A float or int StateParameter of this entity.", true),
          attr("gesture", ValueType::Name,
               "A gesture of the entity's catalog; the case of letters does not matter.", true),
          attr("adverb", ValueType::Name, "An adverb dimension of that gesture.", true)},
         {},
         false,
         "<AdverbBinding parameter=\"arousal\" gesture=\"beat\" adverb=\"speed\"/>"});
    r.addElement({"Body",
                  "The plot: tasks and the perceptions that start them.",
                  Content::None,
                  {attr("startImmediately", ValueType::TaskRefList,
                        "Tasks started when the presentation begins, separated by commas.")},
                  {"Task", "Perception"},
                  false,
                  "<Body startImmediately=\"intro\">\n  <Task name=\"intro\">...</Task>\n</Body>"});
    r.addElement(
        {"Task",
         "A part of the plot, performed \"in one piece\": a sequential container with a "
         "priority that its task manager schedules (thesis 4.3). A higher priority preempts "
         "the running task of the same manager; the preempted task waits until every "
         "higher-priority task has finished and then resumes.",
         Content::None,
         {attr("name", ValueType::Name, "The task name, unique among activities.", true),
          attr("priority", ValueType::Integer,
               "Higher numbers preempt lower ones; equal priorities queue in start order.", false,
               "0"),
          attr("manager", ValueType::ManagerRef,
               "The task manager: an entity name, or `scene` for the scene's manager.", false,
               "scene"),
          attr("startOn", ValueType::EventRefList,
               "Starts the task on a perception (`yukiSaysTomorrow`) or on another activity's "
               "event (`intro.end`). Several references separated by commas."),
          attr("stopOn", ValueType::EventRefList, "Stops the task when the event happens."),
          attr("resume", ValueType::Enum,
               "After a preemption: `continue` starts the interrupted child again, `restart` "
               "starts the task over.",
               false, "continue", {"continue", "restart"})},
         kActions,
         true,
         "<Task name=\"reply\" priority=\"2\" manager=\"yuki\" startOn=\"yukiSaysTomorrow\">\n"
         "  <Action>yuki.speak(\"Tomorrow is fine.\")</Action>\n</Task>"});
    r.addElement(
        {"Perception",
         "Listens to entity states and fires when its trigger happens and its "
         "condition holds (thesis 4.3); tasks start on it. The trigger is "
         "`onEvent(entity, \"state\", value)` (the state takes the value) or "
         "`onChange(entity, \"state\")` (any change). Without a trigger the perception "
         "fires whenever its condition becomes true.",
         Content::Trigger,
         {attr("name", ValueType::Name, "The perception name, unique among activities.", true),
          attr("condition", ValueType::Condition,
               "Must hold when the trigger happens, e.g. "
               "`yuki.extraversion > 0.5 and user.attention < 0.3`.")},
         {},
         true,
         "<Perception name=\"yukiSaysTomorrow\"> onEvent(yuki, \"saysWord\", \"tomorrow\") "
         "</Perception>"});
    r.addElement({"Action",
                  "A concrete action: one command to an entity, `entity.command(arguments)`.",
                  Content::Command,
                  activityAttributes(),
                  {},
                  true,
                  "<Action name=\"hello\"> yuki.speak(\"Hello, my name is Yuki.\") </Action>"});
    r.addElement(
        {"Parallel", "Starts all its children at once and ends when every child has ended.",
         Content::None, activityAttributes(), kActions, true,
         "<Parallel>\n  <Action> yuki.speak(\"Let's talk about this tomorrow.\") </Action>\n"
         "  <Action> yuki.gesture(\"Invite\") </Action>\n</Parallel>"});
    r.addElement({"Sequential", "Performs its children one after the other.", Content::None,
                  activityAttributes(), kActions, true,
                  "<Sequential>\n  <Action> yuki.speak(\"First.\") </Action>\n"
                  "  <Action> yuki.speak(\"Second.\") </Action>\n</Sequential>"});
    r.addElement(
        {"Selected",
         "Performs one of its children: the first whose `condition` holds, else one "
         "of those without a condition, drawn by `weight` with the seeded random "
         "generator.",
         Content::None, activityAttributes(), kActions, true,
         "<Selected>\n  <Action condition=\"yuki.mood == 'happy'\"> yuki.gesture(\"beat\") "
         "</Action>\n  <Action weight=\"2\"> yuki.speak(\"Hm.\") </Action>\n"
         "  <Action weight=\"1\"> yuki.speak(\"Well.\") </Action>\n</Selected>"});

    // ---- entity types -----------------------------------------------------------------
    EntityTypeSpec scene{"scene",
                         "The scene itself: always present under the name `scene`, never "
                         "declared. It owns the scene task manager.",
                         {{"startTask",
                           {arg("task", ArgType::TaskRef, "The task to start.")},
                           {},
                           false,
                           true,
                           "Starts a task (it enters its manager's queue) once the action "
                           "has ended, in the same instant; a task that runs or waits "
                           "already is left as it is. Tasks that start each other, or "
                           "themselves, without time passing are a runaway loop.",
                           "scene.startTask(\"reply\")",
                           taskBehaviour(TaskChange::Start)},
                          {"stopTask",
                           {arg("task", ArgType::TaskRef, "The task to stop.")},
                           {},
                           false,
                           true,
                           "Stops a task, running or waiting.",
                           "scene.stopTask(\"intro\")",
                           taskBehaviour(TaskChange::Stop)},
                          waitCommand()},
                         {},
                         {},
                         false,
                         false};
    r.addEntityType(scene);

    EntityTypeSpec human{
        "human",
        "A virtual agent: speech, gesture, gaze and text bubbles, each on its own channel. "
        "Actions on one channel queue; different channels run in parallel.",
        {{"speak",
          {arg("text", ArgType::String, "The utterance.")},
          {arg("rate", ArgType::Number,
               "Words per minute for this utterance (80-450), over the entity's `rate`.", true),
           arg("pitch", ArgType::Number,
               "The pitch for this utterance (0-99), over the entity's `pitch`.", true),
           arg("volume", ArgType::Number,
               "The volume for this utterance in percent (0-200), over the entity's `volume`.",
               true)},
          false,
          false,
          "Says the text with the entity's voice. Each word is a subaction: `q[4].begin` is "
          "the moment the fourth word starts. While speaking, `saysWord` holds the current "
          "word, and the character's mouth follows the phonemes.",
          "yuki.speak(\"Now what do you think, ken?\")",
          onChannel(
              Channel::Speech, Subactions::Words,
              [](ActionHost &host, const script::Command &c) { host.speak(textArgument(c, 0)); })},
         {"write",
          {arg("text", ArgType::String, "The text."),
           arg("seconds", ArgType::Number, "How long the bubble stays. Default: by length.", true)},
          {},
          false,
          false,
          "Shows the text in a bubble beside the agent.",
          "yuki.write(\"Welcome!\")",
          onChannel(Channel::Text, Subactions::None,
                    [](ActionHost &host, const script::Command &c) {
                        const script::Value *seconds = positional(c, 1);
                        host.endAfter(seconds ? seconds->number
                                              : 1.5 + 0.05 * double(textArgument(c, 0).size()));
                    })},
         {"gesture",
          {arg("name", ArgType::GestureRef,
               "A gesture of the entity's catalog; the case of letters does not matter "
               "(`\"Invite\"` is `invite`).")},
          {arg("repeat", ArgType::Bool, "Repeat the performing phase until stopped.", true,
               "false"),
           arg("interrupt", ArgType::Bool,
               "Interrupt the running gesture at once instead of queueing after it.", true,
               "false"),
           {"variant",
            ArgType::String,
            true,
            "C1ALS",
            "The transition variant into this gesture: C0, C1, C1A, C1AL or C1ALS.",
            {"C0", "C1", "C1A", "C1AL", "C1ALS"}}},
          true,
          false,
          "Performs a gesture. Other named arguments set its adverbs, e.g. "
          "`speed=0.8, amplitude=0.3`. Its phases are subactions: `g[stroke].begin`.",
          "yuki.gesture(\"beat\", speed=0.8, amplitude=0.5)",
          gestureBehaviour(false)},
         {"posture",
          {arg("name", ArgType::GestureRef,
               "A posture of the entity's catalog; the case of letters does not matter.")},
          {},
          true,
          false,
          "Takes a posture and holds it until the next gesture.",
          "yuki.posture(\"armsFolded\")",
          gestureBehaviour(true)},
         {"stopGesture",
          {},
          {},
          false,
          true,
          "Interrupts the running gesture: the agent moves gracefully to the next queued "
          "gesture or to rest.",
          "yuki.stopGesture()",
          atOnce(Channel::Gesture,
                 [](ActionHost &host, const script::Command &) {
                     host.stopGestures();
                     host.end();
                 })},
         {"gaze",
          {arg("target", ArgType::EntityRef, "An entity name, or `camera` to look at the viewer.")},
          {},
          false,
          false,
          "Turns eyes, head and neck toward the target (a person's eyes, an object's "
          "centre, the viewer) and keeps looking at it, on top of any gesture: the head "
          "turns up to 70 degrees to the side and 35 up or down, the eyes 25 more.",
          "yuki.gaze(ken)",
          onChannel(Channel::Gaze, Subactions::None,
                    [](ActionHost &host, const script::Command &c) {
                        host.look(textArgument(c, 0));
                        host.endAfter(kGazeTurnSeconds);
                    })},
         {"stopGaze",
          {},
          {},
          false,
          true,
          "Stops looking at the gaze target: eyes and head turn back to look ahead.",
          "yuki.stopGaze()",
          atOnce(Channel::Gaze,
                 [](ActionHost &host, const script::Command &) {
                     host.look({});
                     host.end();
                 })},
         setStateParameterCommand(),
         waitCommand()},
        {{"saysWord", StateType::String, "The word being uttered, empty between words."},
         {"speaking", StateType::Bool, "True while a speech action runs."},
         {"gesture", StateType::String, "The name of the gesture being performed, or empty."},
         {"gazeTarget", StateType::String, "The name of the gaze target, or empty."},
         {"expression", StateType::String,
          "The facial expression: `neutral` (the default), `smile` (or `happy`, `joy`), "
          "`frown` (`sad`, `angry`) or `surprise` (`surprised`); the face blends into it "
          "within about 0.3 s. Set it with `setStateParameter`.",
          true}},
        [] {
            QList<PropertySpec> p{
                {"voice", ValueType::String,
                 "The espeak-ng voice, e.g. `en+f3` or `en-us+m1`; one espeak-ng does not "
                 "know is a warning.",
                 "en+f3"},
                {"rate", ValueType::Number,
                 "How fast the entity speaks, in words per minute (80-450; espeak-ng's default "
                 "is 175). Word times follow it.",
                 "150"},
                {"pitch", ValueType::Number, "The pitch of the entity's voice, 0-99 (default 50).",
                 "40"},
                {"volume", ValueType::Number,
                 "The loudness of the entity's speech in percent, 0-200 (default 100); what is "
                 "heard and exported, not its timing.",
                 "120"},
                {"resourcePath", ValueType::String,
                 "The character folder, as the Entity's `resourcePath` attribute (which it "
                 "overrides), under the same rules.",
                 "mannequin"}};
            p += placementProperties();
            return p;
        }(),
        true,
        true};
    r.addEntityType(human);

    EntityTypeSpec user{
        "user",
        "The person in front of the screen. Its states hold user input (thesis 4.5), real or "
        "simulated by an input file; author-defined StateParameters add more.",
        {setStateParameterCommand(), waitCommand()},
        {{"saysWord", StateType::String, "The word the user just said."},
         {"attention", StateType::Float, "How attentive the user is, 0 to 1; starts at 1."},
         {"emotion", StateType::String, "The user's recognised emotion, e.g. `happy`."},
         {"gazeAt", StateType::String, "The entity the user looks at."}},
        {},
        true,
        false};
    r.addEntityType(user);

    EntityTypeSpec object{"object",
                          "A thing in the scene that agents can look at.",
                          {setStateParameterCommand(), waitCommand()},
                          {},
                          [] {
                              QList<PropertySpec> p{{"model", ValueType::String,
                                                     "A model file drawn for the object.",
                                                     "props/table.model.xml"}};
                              p += placementProperties();
                              return p;
                          }(),
                          true,
                          false};
    r.addEntityType(object);

    // ---- topics -----------------------------------------------------------------------
    r.addTopic({"Commands",
                "An `Action` holds exactly one command, `entity.command(arguments)`. Arguments "
                "are string literals in double or single quotes (backslash escapes `\\\"`, "
                "`\\\\`, `\\n`), numbers (`0.9`, `-2`), `true` / `false`, identifiers (entity "
                "and task names) and named arguments `name=value` after the positional ones. "
                "A trailing `;` is allowed.\n\n"
                "Typographic quotes (“ ” „ ″ ‘ ’) pasted from a web page or a word processor "
                "are not string delimiters: the checker marks each one and offers to replace "
                "it by a plain quote."});
    r.addTopic({"Sync references",
                "`startOn` and `stopOn` name events of other activities:\n\n"
                "| form | event |\n|---|---|\n"
                "| `q.begin`, `q.end` | activity `q` (an action, a container or a task) begins "
                "or ends |\n"
                "| `q[4].begin`, `q[4].end` | the fourth subaction of `q`: the fourth word of a "
                "speech action, the fourth phase of a gesture action (1-based) |\n"
                "| `g[stroke].begin` | the phase named `stroke` of gesture action `g` |\n"
                "| `p` | perception `p` fires |\n\n"
                "Several references separated by commas mean whichever happens first. Words "
                "are counted as runs of non-space characters that hold a letter or digit, so "
                "in \"Now what do you think, ken?\" word 4 is \"you\".\n\n"
                "Start links that form a cycle in which no time passes (`a` starts on "
                "`b.begin` and `b` on `a.begin`, or an instantaneous task that starts on its "
                "own end) would loop forever and are errors."});
    r.addTopic({"Conditions",
                "A condition (`Perception condition=`, `condition=` of a child of `Selected`) "
                "is an expression over literals and entity states written `entity.state`:\n\n"
                "- numbers, strings in single or double quotes, `true`, `false`;\n"
                "- arithmetic `+ - * / %`, comparison `== != < <= > >=`;\n"
                "- logic `&&`, `||`, `!`, or the words `and`, `or`, `not`, which need no "
                "escaping inside XML attributes (`&&` must be written `&amp;&amp;` there, and "
                "`<` as `&lt;`).\n\n"
                "Example: `condition=\"yuki.extraversion > 0.5 and user.attention &lt; 0.3\"`. "
                "A condition is evaluated when one of the states it reads changes."});
    r.addTopic(
        {"Trace",
         "`mpml3d run FILE [--input IN] [--until S] [--seed N] [--step S] [--trace OUT]` "
         "plays a presentation headless and writes what happens as JSON Lines, one event "
         "per line, in time order; the IDE's event log shows the same events. Every line "
         "has `t` (seconds, three decimals) and `ev`; activity events carry `name` (when "
         "the activity has one), `entity`, `command` and `line` (the script line).\n\n"
         "| `ev` | when | fields |\n|---|---|---|\n"
         "| `task.start` | a task begins | `name`, `manager`, `priority` |\n"
         "| `task.preempt` | a higher-priority task interrupts it | `name`, `manager`, `by` |\n"
         "| `task.resume`, `task.restart` | it continues with the interrupted child, or "
         "starts over | `name`, `manager` |\n"
         "| `task.end`, `task.stop` | it ends, or is stopped | `name`, `manager` |\n"
         "| `action.begin`, `action.end` | a concrete action; `stopped` when interrupted | "
         "`name`, `entity`, `command`, `line` |\n"
         "| `subaction.begin`, `subaction.end` | a word of a speech action, a phase of a "
         "gesture; a stop ends the one it cuts off (`stopped`) | `index` (from 1), `word` "
         "or `phase` |\n"
         "| `speech.word` | a word begins | `entity`, `index`, `word` |\n"
         "| `gesture.begin`, `gesture.end` | a gesture starts or ends | `entity`, "
         "`gesture`, adverbs (bound ones with `<adverb>BoundTo`), `interrupted` |\n"
         "| `gesture.transition` | the body starts a transition (thesis 5.2.3) | `entity`, "
         "`from`, `to` (`rest` for the rest pose; cutting a transition to rest, it comes "
         "`from` the gesture that one left), `variant`, `duration` (seconds) |\n"
         "| `gesture.deferred` | an interruption waits for a vital phase to end | `entity`, "
         "`gesture`, `phase` |\n"
         "| `state.change` | a state takes a new value | `entity`, `state`, `value` |\n"
         "| `perception.fire` | a perception fires | `name` |\n"
         "| `diag` | a runtime problem (runaway loop: more than 10,000 events in one step, "
         "however little time passes between them; speech fallback) | `message`, `line` |"
         "\n\n"
         "Gestures run on the animation engine with the entity's character: their "
         "phases and timing come from its gesture catalog and the adverbs, transitions "
         "join them at the end of their performing phase (after the vital phases that "
         "follow it, which are always played) or when they are interrupted, "
         "and engine events are reported at the end of the step (1/60 s) they happen in. "
         "A posture action ends once its hold begins; the body holds it until the next "
         "gesture or `stopGesture()`. Only without any character do gestures fall back "
         "to fixed timings (1.2 s: preparation 0–0.3 s, stroke 0.3–0.6 s, retraction "
         "0.6–1.2 s; postures 0.8 s). Gaze turns take 0.4 s and text bubbles 1.5 s plus "
         "0.05 s per character. Speech "
         "timing comes from espeak-ng; `saysWord` holds each word without the "
         "punctuation around it.\n\n"
         "Simulated user input files hold one timed change per line, e.g. "
         "`2.5 user.saysWord \"tomorrow\"` or `3.0 user.attention 0.2`; `#` starts a "
         "comment."});
    r.addTopic({"Limits",
                "Scripts are UTF-8 text of at most 64 MiB, nested at most 256 elements deep, "
                "with at most 1024 attributes on one element. A file reports at most 1000 "
                "problems, the first by position; a last diagnostic (`more-diagnostics`, as "
                "severe as the worst of the rest) says how many more there are. "
                "DOCTYPE declarations are rejected: their entities would be expanded or "
                "dropped behind the author's back, and external entities are never fetched. "
                "Only the predefined entities (`&lt; &gt; &amp; &quot; &apos;`) and character "
                "references are allowed."});
    r.addTopic(
        {"Diagnostics",
         "`mpml3d check FILE...` prints one line per problem, "
         "`FILE:LINE:COL: error|warning|note: message [code]` (columns count "
         "characters from 1), or a JSON array with `--format json` that also carries "
         "byte offsets, related locations and fixes. The exit status is 1 when any "
         "error was found.\n\n"
         "| code | severity | what it means |\n|---|---|---|\n"
         "| `xml` | error | the file is not well-formed XML (mismatched or missing end "
         "tags, bad characters, ...) |\n"
         "| `xml-empty` | error | the file holds no element |\n"
         "| `xml-dtd` | error | a DOCTYPE declaration (see [Limits](#limits)) |\n"
         "| `xml-entity` | error | an undefined or external entity reference |\n"
         "| `encoding` | error | the file is not UTF-8, or declares another encoding |\n"
         "| `too-large`, `too-deep`, `too-many-attributes`, `io` | error | a limit was "
         "exceeded, or the file cannot be read |\n"
         "| `more-diagnostics` | error, warning or note | more problems than a file "
         "reports (see [Limits](#limits)); fix the first ones and check again |\n"
         "| `unknown-element`, `unknown-attribute` | error | a name this player does not "
         "know; a close match is suggested and offered as a fix |\n"
         "| `misplaced-element` | error | a known element in the wrong parent |\n"
         "| `missing-attribute` | error | a required attribute is missing |\n"
         "| `invalid-value` | error | a malformed number, vector, boolean, name or choice |\n"
         "| `unexpected-text` | error | text where only elements belong, e.g. a command "
         "outside `<Action>` |\n"
         "| `duplicate-name`, `reserved-name` | error | a name used twice, or `scene` / "
         "`camera` as an entity name |\n"
         "| `syntax`, `unterminated-string`, `empty-action`, `unknown-trigger` | error | "
         "the command, trigger, condition or reference does not parse |\n"
         "| `typographic-quote` | error | “ ” ″ ‘ ’ used as quotes; the fix replaces them |\n"
         "| `number-range`, `number-digits` | error | a number too large (`1e999`) or too small "
         "for a double, or written with digits other than 0-9 (the fix rewrites them); also "
         "in input files |\n"
         "| `unknown-entity`, `unknown-command`, `unknown-state` | error | a command or "
         "state reference that does not resolve |\n"
         "| `wrong-arguments` | error | missing, extra or mistyped command arguments |\n"
         "| `read-only-state` | error | `setStateParameter` on a state the player keeps |\n"
         "| `type-mismatch` | error | a value, comparison or condition of the wrong type |\n"
         "| `unresolved-reference`, `wrong-reference` | error | `startOn`, `stopOn`, "
         "`startImmediately`, `manager` or a task argument that names nothing, or the "
         "wrong kind of thing |\n"
         "| `invalid-subaction` | error | `q[9]` on a five-word utterance, `g[strok]` on a "
         "gesture without that phase, a subaction of "
         "an action that has none |\n"
         "| `start-cycle` | error | start links that would loop without time passing |\n"
         "| `unstarted-task` | warning | a task that nothing starts: not in `startImmediately`, "
         "no `startOn`, no `scene.startTask` names it |\n"
         "| `unused-perception` | warning | a perception that starts nothing: no `startOn` or "
         "`stopOn` names it |\n"
         "| `unreachable-event` | warning | a `startOn` or `stopOn` on an event of an activity "
         "that never runs (it is in a task that never starts, or waits for a `startOn` that "
         "never happens), so the link never fires |\n"
         "| `empty-perception` | error | a perception with neither trigger nor condition |\n"
         "| `missing-resource` | warning | a character folder that cannot be found; the "
         "default character stands in |\n"
         "| `unchecked-gestures` | note | the gestures, adverbs and phases of an entity whose "
         "character cannot be found go unchecked (the stand-in is only for playback) |\n"
         "| `resource-outside` | error | a `resourcePath` that points outside the script's "
         "folder and the shipped characters; nothing there is opened |\n"
         "| `resource-leaves-folder` | warning | a `resourcePath` that leaves the script's "
         "folder for the shipped characters; the message says where it points |\n"
         "| `unknown-voice` | warning | a `voice` espeak-ng does not know; its speech would "
         "be silent, with estimated word times |\n"
         "| `unknown-gesture`, `unknown-adverb` | error | a gesture the character's catalog "
         "does not have, or an adverb its gesture does not have (in commands and "
         "`<AdverbBinding>`) |\n"
         "| `adverb-range` | warning | an adverb value outside its dimension's range (it is "
         "clamped) |\n"
         "| `character-load` | error | a character folder that exists but cannot be loaded "
         "(the message gives the file, line and problem); `run` refuses the script |\n"
         "| `ineffective-attribute` | warning | `condition` or `weight` outside "
         "`<Selected>` |\n"
         "| `unknown-property` | note | a property this player ignores (properties are "
         "player specific) |\n\n"
         "`mpml3d check gestures.xml` (and the editor, for an open gestures file) checks a "
         "gesture catalog instead: the file itself and the animation and model files it "
         "names (relative to it). Distances between samples are taken on the adverb axes "
         "normalised to their ranges, `(value - min) / (max - min)`, as the engine weighs "
         "the samples: an axis from 0 to 100 weighs as much as one from 0 to 1. A problem "
         "in an animation or model file is reported at the attribute that names the file, "
         "with the line in that file in the message. The phases of a gesture's samples are "
         "compared with those of the sample most of the others agree with: the sample that "
         "differs is the one reported.\n\n"
         "| code | severity | what it means |\n|---|---|---|\n"
         "| `catalog-format` | error | the gestures file does not read (not well-formed, an "
         "unknown element or attribute, a position with the wrong number of coordinates, a "
         "gesture without samples, ...) |\n"
         "| `catalog-duplicate-gesture` | error | a gesture name used twice (names are "
         "compared ignoring case) |\n"
         "| `catalog-adverb-range` | error | an adverb range with min >= max |\n"
         "| `catalog-adverb-default` | error | an adverb default outside its range |\n"
         "| `catalog-adverb-scale` | warning | adverb ranges of one gesture whose widths "
         "differ 10 times or more: without the normalisation the widest would dominate the "
         "distances; positions typed as raw values are that much coarser on the narrow axis |\n"
         "| `catalog-sample-outside` | error | a sample coordinate outside its adverb's range |\n"
         "| `catalog-sample-duplicate` | error | two samples of a gesture at the same "
         "position |\n"
         "| `catalog-sample-close` | warning | two samples closer than 0.01 on the normalised "
         "axes: the blend swings from one to the other between them |\n"
         "| `catalog-missing-animation` | error | a sample's (or the secondary motion's) "
         "animation file that does not exist, or lies outside the catalog's folder |\n"
         "| `catalog-animation-format` | error | an animation file that does not read (its "
         "line, column and problem are in the message) |\n"
         "| `catalog-model` | error | the model file is missing or does not read (the "
         "joints go unchecked) |\n"
         "| `catalog-animation-joints` | error | an animation channel of a joint the model "
         "does not have |\n"
         "| `catalog-phase-missing` | error | a sample with more or fewer phases than the "
         "gesture's other samples (the names it lacks or adds are given) |\n"
         "| `catalog-phase-order` | error | the other samples' phases in another order |\n"
         "| `catalog-phase-names` | error | a phase named differently from the other "
         "samples' at the same place |\n"
         "| `catalog-phase-flags` | error | a phase whose flags (performing, vital, "
         "vitalHold) differ from the other samples' |\n"
         "| `catalog-phase-boundaries` | error | phase boundaries that do not pair up with "
         "the other samples' (a gap between phases in one of them) |"});
    return r;
}

const Registry &Registry::builtin()
{
    static const Registry r = makeBuiltin();
    return r;
}

} // namespace mpml3d::lang
