<?xml version="1.0" encoding="UTF-8"?>
<Model version="1" name="mannequin">
    <Joints>
        <Joint name="hips" offset="0 0.959999979 0" rotation="1 0 0 0" length="0.100000001"/>
        <Joint name="spine" parent="hips" offset="0 0.0999999642 -0.0120000001" rotation="1 0 0 0" length="0.180136114"/>
        <Joint name="chest" parent="spine" offset="0 0.180000067 0.00700000022" rotation="1 0 0 0" length="0.210535064"/>
        <Joint name="neck" parent="chest" offset="0 0.210000038 -0.0149999997" rotation="1 0 0 0" length="0.0961768255"/>
        <Joint name="head" parent="neck" offset="0 0.0949999094 0.0149999997" rotation="1 0 0 0" length="0.159999996"/>
        <Joint name="eye_L" parent="head" offset="0.0309999995 0.0490000248 0.0850000009" rotation="1 0 0 0" length="0.0120000001"/>
        <Joint name="eye_R" parent="head" offset="-0.0309999995 0.0490000248 0.0850000009" rotation="1 0 0 0" length="0.0120000001"/>
        <Joint name="shoulder_L" parent="chest" offset="0.0219999999 0.15199995 0.0350000001" rotation="1 0 0 0" length="0.165825203"/>
        <Joint name="upperArm_L" parent="shoulder_L" offset="0.159999996 -0.00699996948 -0.0429999977" rotation="1 0 0 0" length="0.306742519"/>
        <Joint name="forearm_L" parent="upperArm_L" offset="0.0209999979 -0.304999948 -0.0249999985" rotation="1 0 0 0" length="0.250657171"/>
        <Joint name="hand_L" parent="forearm_L" offset="0.0100000054 -0.248000026 0.0350000001" rotation="1 0 0 0" length="0.0949999988"/>
        <Joint name="thumb1_L" parent="hand_L" offset="-0.00800000131 -0.0180000067 0.0260000005" rotation="1 0 0 0" length="0.0399999991"/>
        <Joint name="thumb2_L" parent="thumb1_L" offset="-0.0100630969 -0.0342144966 0.0181135628" rotation="1 0 0 0" length="0.0320000015"/>
        <Joint name="thumb3_L" parent="thumb2_L" offset="-0.0125583708 -0.0260123014 0.0137712285" rotation="1 0 0 0" length="0.0270000007"/>
        <Joint name="index1_L" parent="hand_L" offset="0.00300000608 -0.0899999738 0.0300000012" rotation="1 0 0 0" length="0.0419999994"/>
        <Joint name="index2_L" parent="index1_L" offset="-0.00208699703 -0.0417399406 0.00417399406" rotation="1 0 0 0" length="0.0250000004"/>
        <Joint name="index3_L" parent="index2_L" offset="-0.00612525642 -0.0241177082 0.00241177343" rotation="1 0 0 0" length="0.0209999997"/>
        <Joint name="middle1_L" parent="hand_L" offset="0.00300000608 -0.0939999819 0.00899999961" rotation="1 0 0 0" length="0.0460000001"/>
        <Joint name="middle2_L" parent="middle1_L" offset="-0.00229713321 -0.0459426045 0" rotation="1 0 0 0" length="0.0280000009"/>
        <Joint name="middle3_L" parent="middle2_L" offset="-0.0073967278 -0.0270053148 0" rotation="1 0 0 0" length="0.023"/>
        <Joint name="ring1_L" parent="hand_L" offset="0.00200000405 -0.0909999609 -0.00999999978" rotation="1 0 0 0" length="0.0430000015"/>
        <Joint name="ring2_L" parent="ring1_L" offset="-0.0021404922 -0.0428099036 -0.00342479348" rotation="1 0 0 0" length="0.0260000005"/>
        <Joint name="ring3_L" parent="ring2_L" offset="-0.00735339522 -0.0248590708 -0.00198872387" rotation="1 0 0 0" length="0.0209999997"/>
        <Joint name="pinky1_L" parent="hand_L" offset="0 -0.0839999914 -0.0269999988" rotation="1 0 0 0" length="0.0340000018"/>
        <Joint name="pinky2_L" parent="pinky1_L" offset="-0.00167109072 -0.0334218144 -0.00601592101" rotation="1 0 0 0" length="0.0199999996"/>
        <Joint name="pinky3_L" parent="pinky2_L" offset="-0.0060185194 -0.0187712908 -0.00337883085" rotation="1 0 0 0" length="0.0179999992"/>
        <Joint name="thigh_L" parent="hips" offset="0.0900000036 -0.0600000024 0" rotation="1 0 0 0" length="0.41020602"/>
        <Joint name="shin_L" parent="thigh_L" offset="0.00499999523 -0.409999967 0.0120000001" rotation="1 0 0 0" length="0.406292975"/>
        <Joint name="foot_L" parent="shin_L" offset="0.00500000268 -0.405000001 -0.0319999978" rotation="1 0 0 0" length="0.153730288"/>
        <Joint name="toe_L" parent="foot_L" offset="0.00800000131 -0.063000001 0.140000001" rotation="1 0 0 0" length="0.0649999976"/>
        <Joint name="shoulder_R" parent="chest" offset="-0.0219999999 0.15199995 0.0350000001" rotation="1 0 0 0" length="0.165825203"/>
        <Joint name="upperArm_R" parent="shoulder_R" offset="-0.159999996 -0.00699996948 -0.0429999977" rotation="1 0 0 0" length="0.306742519"/>
        <Joint name="forearm_R" parent="upperArm_R" offset="-0.0209999979 -0.304999948 -0.0249999985" rotation="1 0 0 0" length="0.250657171"/>
        <Joint name="hand_R" parent="forearm_R" offset="-0.0100000054 -0.248000026 0.0350000001" rotation="1 0 0 0" length="0.0949999988"/>
        <Joint name="thumb1_R" parent="hand_R" offset="0.00800000131 -0.0180000067 0.0260000005" rotation="1 0 0 0" length="0.0399999991"/>
        <Joint name="thumb2_R" parent="thumb1_R" offset="0.0100630969 -0.0342144966 0.0181135628" rotation="1 0 0 0" length="0.0320000015"/>
        <Joint name="thumb3_R" parent="thumb2_R" offset="0.0125583708 -0.0260123014 0.0137712285" rotation="1 0 0 0" length="0.0270000007"/>
        <Joint name="index1_R" parent="hand_R" offset="-0.00300000608 -0.0899999738 0.0300000012" rotation="1 0 0 0" length="0.0419999994"/>
        <Joint name="index2_R" parent="index1_R" offset="0.00208699703 -0.0417399406 0.00417399406" rotation="1 0 0 0" length="0.0250000004"/>
        <Joint name="index3_R" parent="index2_R" offset="0.00612525642 -0.0241177082 0.00241177343" rotation="1 0 0 0" length="0.0209999997"/>
        <Joint name="middle1_R" parent="hand_R" offset="-0.00300000608 -0.0939999819 0.00899999961" rotation="1 0 0 0" length="0.0460000001"/>
        <Joint name="middle2_R" parent="middle1_R" offset="0.00229713321 -0.0459426045 0" rotation="1 0 0 0" length="0.0280000009"/>
        <Joint name="middle3_R" parent="middle2_R" offset="0.0073967278 -0.0270053148 0" rotation="1 0 0 0" length="0.023"/>
        <Joint name="ring1_R" parent="hand_R" offset="-0.00200000405 -0.0909999609 -0.00999999978" rotation="1 0 0 0" length="0.0430000015"/>
        <Joint name="ring2_R" parent="ring1_R" offset="0.0021404922 -0.0428099036 -0.00342479348" rotation="1 0 0 0" length="0.0260000005"/>
        <Joint name="ring3_R" parent="ring2_R" offset="0.00735339522 -0.0248590708 -0.00198872387" rotation="1 0 0 0" length="0.0209999997"/>
        <Joint name="pinky1_R" parent="hand_R" offset="0 -0.0839999914 -0.0269999988" rotation="1 0 0 0" length="0.0340000018"/>
        <Joint name="pinky2_R" parent="pinky1_R" offset="0.00167109072 -0.0334218144 -0.00601592101" rotation="1 0 0 0" length="0.0199999996"/>
        <Joint name="pinky3_R" parent="pinky2_R" offset="0.0060185194 -0.0187712908 -0.00337883085" rotation="1 0 0 0" length="0.0179999992"/>
        <Joint name="thigh_R" parent="hips" offset="-0.0900000036 -0.0600000024 0" rotation="1 0 0 0" length="0.41020602"/>
        <Joint name="shin_R" parent="thigh_R" offset="-0.00499999523 -0.409999967 0.0120000001" rotation="1 0 0 0" length="0.406292975"/>
        <Joint name="foot_R" parent="shin_R" offset="-0.00500000268 -0.405000001 -0.0319999978" rotation="1 0 0 0" length="0.153730288"/>
        <Joint name="toe_R" parent="foot_R" offset="-0.00800000131 -0.063000001 0.140000001" rotation="1 0 0 0" length="0.0649999976"/>
    </Joints>
    <Meshes>
        <Mesh file="mannequin.skin.mesh.xml" name="skin" material="skin" color="0.910000026 0.74000001 0.620000005 1"/>
        <Mesh file="mannequin.shirt.mesh.xml" name="shirt" material="shirt" color="0.280000001 0.430000007 0.660000026 1"/>
        <Mesh file="mannequin.trousers.mesh.xml" name="trousers" material="trousers" color="0.209999993 0.219999999 0.25999999 1"/>
        <Mesh file="mannequin.shoes.mesh.xml" name="shoes" material="shoes" color="0.300000012 0.189999998 0.119999997 1"/>
        <Mesh file="mannequin.head.mesh.xml" name="head" material="skin" color="0.910000026 0.74000001 0.620000005 1"/>
        <Mesh file="mannequin.eyes.mesh.xml" name="eyes" material="eyes" color="0.959999979 0.949999988 0.930000007 1"/>
        <Mesh file="mannequin.irises.mesh.xml" name="irises" material="iris" color="0.330000013 0.219999999 0.119999997 1"/>
        <Mesh file="mannequin.pupils.mesh.xml" name="pupils" material="pupil" color="0.0399999991 0.0299999993 0.0299999993 1"/>
        <Mesh file="mannequin.hair.mesh.xml" name="hair" material="hair" color="0.239999995 0.150000006 0.0900000036 1"/>
        <Mesh file="mannequin.brows.mesh.xml" name="brows" material="hair" color="0.239999995 0.150000006 0.0900000036 1"/>
        <Mesh file="mannequin.mouth.mesh.xml" name="mouth" material="mouth" color="0.419999987 0.129999995 0.129999995 1"/>
        <Mesh file="mannequin.teeth.mesh.xml" name="teeth" material="teeth" color="0.949999988 0.930000007 0.870000005 1"/>
    </Meshes>
</Model>
