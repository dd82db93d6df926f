<?xml version="1.0" encoding="UTF-8"?>
<Animation version="1" name="restPose" duration="1">
    <Phases>
        <Phase name="preparation" begin="0" end="0.200000003"/>
        <Phase name="hold" begin="0.200000003" end="0.800000012" performing="true"/>
        <Phase name="retraction" begin="0.800000012" end="1"/>
    </Phases>
    <Channel joint="spine" type="rotation">
        0 1 0 0 0
        0.200000003 1 0 0 0
        0.800000012 1 0 0 0
        1 1 0 0 0
    </Channel>
    <Channel joint="chest" type="rotation">
        0 1 0 0 0
        0.200000003 1 0 0 0
        0.800000012 1 0 0 0
        1 1 0 0 0
    </Channel>
    <Channel joint="neck" type="rotation">
        0 1 0 0 0
        0.200000003 1 0 0 0
        0.800000012 1 0 0 0
        1 1 0 0 0
    </Channel>
    <Channel joint="head" type="rotation">
        0 1 0 0 0
        0.200000003 1 0 0 0
        0.800000012 1 0 0 0
        1 1 0 0 0
    </Channel>
</Animation>
