#include "templates.h"

#include <QCoreApplication>

namespace mpml3d::editor {

const QList<DocumentTemplate> &documentTemplates()
{
    static const QList<DocumentTemplate> templates{
        {QCoreApplication::translate("Templates", "Empty Presentation"),
         QStringLiteral(R"(<?xml version="1.0" encoding="UTF-8"?>
<MPML3D version="1.0">
  <Head>
    <Title>Untitled</Title>
    <Entities>
    </Entities>
  </Head>
  <Body>
  </Body>
</MPML3D>
)")},
        {QCoreApplication::translate("Templates", "One Agent and a User"),
         QStringLiteral(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- An agent greets the user and answers when the user says "hello". -->
<MPML3D version="1.0">
  <Head>
    <Title>Greeting</Title>
    <Entities>
      <Entity type="human" name="agent" resourcePath="mannequin">
        <Property name="voice">en+f3</Property>
      </Entity>
      <Entity type="user" name="user"/>
    </Entities>
  </Head>
  <Body startImmediately="greet">
    <Perception name="userSaysHello"> onEvent(user, "saysWord", "hello") </Perception>

    <Task name="greet" manager="agent">
      <Action> agent.gaze(camera) </Action>
      <Action> agent.gesture("wave") </Action>
      <Action> agent.speak("Hello! Say hello to me.") </Action>
    </Task>

    <Task name="answer" priority="1" manager="agent" startOn="userSaysHello">
      <Action> agent.gesture("beat", speed=0.5) </Action>
      <Action> agent.speak("Nice to meet you.") </Action>
    </Task>
  </Body>
</MPML3D>
)")},
        {QCoreApplication::translate("Templates", "Gesture Catalog"),
         QStringLiteral(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- A gesture catalog: save it as gestures.xml in a character folder, beside the model
     and the animations it names (see the shipped characters/mannequin). -->
<Gestures version="1" model="character.model.xml">
    <Gesture name="restPose" type="posture">
        <Doc>Stands relaxed.</Doc>
        <Sample animation="animations/restPose.anim.xml"/>
    </Gesture>
    <Gesture name="beat" type="culmination">
        <Doc>A baton beat on the stressed word; speed shortens every phase.</Doc>
        <Adverb name="speed" min="0" max="1" default="0.5"/>
        <Sample animation="animations/beat_slow.anim.xml" position="0"/>
        <Sample animation="animations/beat_fast.anim.xml" position="1"/>
    </Gesture>
</Gestures>
)")},
    };
    return templates;
}

} // namespace mpml3d::editor
