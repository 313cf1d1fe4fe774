<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T14:25:20.968663+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="town01_t.nod.xml"/>
        <edge-files value="town01_t.edg.xml"/>
    </input>

    <output>
        <output-file value="town01_t.net.xml"/>
        <output.street-names value="false"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.internal-link-detail value="20"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" junctionLinkDetail="20" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-300.00,-300.00,0.00,300.00" origBoundary="-300.00,-300.00,0.00,300.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="6.81" length="9.74" width="4.00" shape="-2.00,8.00 -2.02,7.39 -2.07,6.80 -2.15,6.25 -2.27,5.74 -2.42,5.26 -2.60,4.81 -2.81,4.39 -3.06,4.01 -3.35,3.66 -3.66,3.35 -4.01,3.06 -4.39,2.81 -4.81,2.60 -5.26,2.42 -5.74,2.27 -6.25,2.15 -6.80,2.07 -7.39,2.02 -8.00,2.00"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="16.00" width="4.00" shape="-2.00,8.00 -2.00,-8.00"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="13.89" length="16.00" width="4.00" shape="2.00,-8.00 2.00,8.00"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.58" length="5.45" width="4.00" shape="2.00,-8.00 1.97,-6.98 1.89,-6.01 1.75,-5.09 1.56,-4.23 1.31,-3.43 1.00,-2.68"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.58" length="10.78" width="4.00" shape="1.00,-2.68 0.64,-1.99 0.23,-1.35 -0.24,-0.77 -0.77,-0.24 -1.35,0.23 -1.99,0.64 -2.68,1.00 -3.43,1.31 -4.23,1.56 -5.09,1.75 -6.01,1.89 -6.98,1.97 -8.00,2.00"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="6.81" length="9.74" width="4.00" shape="-8.00,-2.00 -7.39,-2.02 -6.80,-2.07 -6.25,-2.15 -5.74,-2.27 -5.26,-2.42 -4.81,-2.60 -4.39,-2.81 -4.01,-3.06 -3.66,-3.35 -3.35,-3.66 -3.06,-4.01 -2.81,-4.39 -2.60,-4.81 -2.42,-5.26 -2.27,-5.74 -2.15,-6.25 -2.07,-6.80 -2.02,-7.39 -2.00,-8.00"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="8.58" length="16.23" width="4.00" shape="-8.00,-2.00 -6.98,-1.97 -6.01,-1.89 -5.09,-1.75 -4.23,-1.56 -3.43,-1.31 -2.68,-1.00 -1.99,-0.64 -1.35,-0.23 -0.77,0.24 -0.24,0.77 0.23,1.35 0.64,1.99 1.00,2.68 1.31,3.43 1.56,4.23 1.75,5.09 1.89,6.01 1.97,6.98 2.00,8.00"/>
    </edge>

    <edge id="bottom_in" from="bottom" to="C" priority="2">
        <lane id="bottom_in_0" index="0" speed="13.89" length="292.00" width="4.00" shape="2.00,-300.00 2.00,-8.00"/>
    </edge>
    <edge id="bottom_out" from="C" to="bottom" priority="2">
        <lane id="bottom_out_0" index="0" speed="13.89" length="292.00" width="4.00" shape="-2.00,-8.00 -2.00,-300.00"/>
    </edge>
    <edge id="left_in" from="left" to="C" priority="1">
        <lane id="left_in_0" index="0" speed="13.89" length="292.00" width="4.00" shape="-300.00,-2.00 -8.00,-2.00"/>
    </edge>
    <edge id="left_out" from="C" to="left" priority="1">
        <lane id="left_out_0" index="0" speed="13.89" length="292.00" width="4.00" shape="-8.00,2.00 -300.00,2.00"/>
    </edge>
    <edge id="top_in" from="top" to="C" priority="2">
        <lane id="top_in_0" index="0" speed="13.89" length="292.00" width="4.00" shape="-2.00,300.00 -2.00,8.00"/>
    </edge>
    <edge id="top_out" from="C" to="top" priority="2">
        <lane id="top_out_0" index="0" speed="13.89" length="292.00" width="4.00" shape="2.00,8.00 2.00,300.00"/>
    </edge>

    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="top_in_0 bottom_in_0 left_in_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_6_0 :C_4_0 :C_5_0" shape="-4.00,8.00 4.00,8.00 4.00,-8.00 -4.00,-8.00 -4.44,-5.78 -5.00,-5.00 -5.78,-4.44 -6.78,-4.11 -8.00,-4.00 -8.00,4.00 -5.78,4.44 -5.00,5.00 -4.44,5.78 -4.11,6.78">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="000000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="1"/>
        <request index="4" response="000010" foes="000010" cont="0"/>
        <request index="5" response="001110" foes="001110" cont="0"/>
    </junction>
    <junction id="bottom" type="dead_end" x="0.00" y="-300.00" incLanes="bottom_out_0" intLanes="" shape="0.00,-300.00 -4.00,-300.00 0.00,-300.00"/>
    <junction id="left" type="dead_end" x="-300.00" y="0.00" incLanes="left_out_0" intLanes="" shape="-300.00,0.00 -300.00,4.00 -300.00,0.00"/>
    <junction id="top" type="dead_end" x="0.00" y="300.00" incLanes="top_out_0" intLanes="" shape="0.00,300.00 4.00,300.00 0.00,300.00"/>

    <junction id=":C_6_0" type="internal" x="1.00" y="-2.68" incLanes=":C_3_0 top_in_0" intLanes=":C_0_0 :C_1_0 :C_5_0"/>

    <connection from="bottom_in" to="top_out" fromLane="0" toLane="0" via=":C_2_0" dir="s" state="M"/>
    <connection from="bottom_in" to="left_out" fromLane="0" toLane="0" via=":C_3_0" dir="l" state="m"/>
    <connection from="left_in" to="bottom_out" fromLane="0" toLane="0" via=":C_4_0" dir="r" state="m"/>
    <connection from="left_in" to="top_out" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="m"/>
    <connection from="top_in" to="left_out" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="M"/>
    <connection from="top_in" to="bottom_out" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="M"/>

    <connection from=":C_0" to="left_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="bottom_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="top_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_3" to="left_out" fromLane="0" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from=":C_6" to="left_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_4" to="bottom_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="top_out" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
