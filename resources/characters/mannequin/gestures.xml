<?xml version="1.0" encoding="UTF-8"?>
<Gestures version="1" model="mannequin.model.xml" secondary="animations/sway.anim.xml">
    <Gesture name="restPose" type="posture">
        <Doc>Stands relaxed with the arms hanging beside the torso.</Doc>
        <Sample animation="animations/restPose.anim.xml"/>
    </Gesture>
    <Gesture name="beat" type="culmination">
        <Doc>A baton: the right hand rises in front of the body and beats down on the stressed word. speed shortens every phase, amplitude makes the beat larger and involves the head.</Doc>
        <Adverb name="speed" min="0" max="1" default="0.5"/>
        <Adverb name="amplitude" min="0" max="1" default="0.5"/>
        <Sample animation="animations/beat_slow_small.anim.xml" position="0 0"/>
        <Sample animation="animations/beat_slow_large.anim.xml" position="0 1"/>
        <Sample animation="animations/beat_fast_small.anim.xml" position="1 0"/>
        <Sample animation="animations/beat_fast_large.anim.xml" position="1 1"/>
    </Gesture>
    <Gesture name="wave" type="motion">
        <Doc>Waving hello with the raised right hand. The stroke is one wave cycle that starts and ends in the same pose, so it can be repeated. speed shortens the cycle, amplitude widens it.</Doc>
        <Adverb name="speed" min="0" max="1" default="0.5"/>
        <Adverb name="amplitude" min="0" max="1" default="0.5"/>
        <Sample animation="animations/wave_slow_small.anim.xml" position="0 0"/>
        <Sample animation="animations/wave_slow_large.anim.xml" position="0 1"/>
        <Sample animation="animations/wave_fast_small.anim.xml" position="1 0"/>
        <Sample animation="animations/wave_fast_large.anim.xml" position="1 1"/>
    </Gesture>
    <Gesture name="point" type="culmination">
        <Doc>Points with the right index finger. direction runs from the character's left (0) over straight ahead (0.5) to its right (1), height from low (0) to high (1).</Doc>
        <Adverb name="direction" min="0" max="1" default="0.5"/>
        <Adverb name="height" min="0" max="1" default="0.5"/>
        <Sample animation="animations/point_left_low.anim.xml" position="0 0"/>
        <Sample animation="animations/point_left_high.anim.xml" position="0 1"/>
        <Sample animation="animations/point_ahead_low.anim.xml" position="0.5 0"/>
        <Sample animation="animations/point_ahead_high.anim.xml" position="0.5 1"/>
        <Sample animation="animations/point_right_low.anim.xml" position="1 0"/>
        <Sample animation="animations/point_right_high.anim.xml" position="1 1"/>
    </Gesture>
    <Gesture name="invite" type="culmination">
        <Doc>Offers the open right palm to the listener (&quot;please&quot;, &quot;go ahead&quot;). With amplitude the hand reaches further and the left hand joins in.</Doc>
        <Adverb name="amplitude" min="0" max="1" default="0.5"/>
        <Sample animation="animations/invite_small.anim.xml" position="0"/>
        <Sample animation="animations/invite_large.anim.xml" position="1"/>
    </Gesture>
    <Gesture name="shrug" type="culmination">
        <Doc>&quot;I don't know&quot;: both shoulders rise, the forearms turn out with the palms up and the head tilts. amplitude raises the shoulders higher and opens the arms wider.</Doc>
        <Adverb name="amplitude" min="0" max="1" default="0.5"/>
        <Sample animation="animations/shrug_small.anim.xml" position="0"/>
        <Sample animation="animations/shrug_large.anim.xml" position="1"/>
    </Gesture>
    <Gesture name="nod" type="culmination">
        <Doc>Nods in agreement: down, a little up, down again. amplitude deepens it.</Doc>
        <Adverb name="amplitude" min="0" max="1" default="0.5"/>
        <Sample animation="animations/nod_small.anim.xml" position="0"/>
        <Sample animation="animations/nod_large.anim.xml" position="1"/>
    </Gesture>
    <Gesture name="think" type="posture">
        <Doc>Pondering: the right hand goes to the chin, the left forearm rests across the waist under the right elbow, the eyes look up and aside.</Doc>
        <Sample animation="animations/think.anim.xml"/>
    </Gesture>
    <Gesture name="armsFolded" type="posture">
        <Doc>Folds the arms on the chest, the right forearm over the left. Folding, holding and unfolding are vital: an interruption waits until the arms are apart again.</Doc>
        <Sample animation="animations/armsFolded.anim.xml"/>
    </Gesture>
    <Gesture name="handsBehindBack" type="posture">
        <Doc>Clasps the hands behind the back. Reaching back and returning are vital, the hold is a vital hold that an interruption skips.</Doc>
        <Sample animation="animations/handsBehindBack.anim.xml"/>
    </Gesture>
</Gestures>
