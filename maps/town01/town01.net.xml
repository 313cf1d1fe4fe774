<?xml version="1.0" encoding="UTF-8"?>

<!-- Town01.xodr (SHA-256 97a7f6ac67812567e5c8ee0599cd823b23f80f30f3f97c502212e38b72e2b709) imported by planner.maps with Eclipse SUMO netconvert 1.28.0: tls.discard-loaded=true, no-turnarounds=true, junctions.internal-link-detail=20, no-warnings=true -->

<net version="1.20" junctionCornerDetail="5" junctionLinkDetail="20" rectangularLaneCut="true" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.06,328.61" convBoundary="0.00,0.00,394.44,328.66" origBoundary="0.000000,0.000000,0.000000,0.000000" projParameter="+proj=tmerc +lat_0=0 +lon_0=0 +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m +geoidgrids=egm96_15.gtx +vunits=m +no_defs "/>

    <type id="driving" priority="1" speed="13.89" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" width="3.65"/>

    <edge id=":11.0_0" function="internal">
        <lane id=":11.0_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.30" width="4.00" shape="384.80,330.59 384.50,330.59"/>
    </edge>
    <edge id=":11.0_1" function="internal">
        <lane id=":11.0_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.30" width="4.00" shape="384.50,326.59 384.80,326.59">
            <param key="signalID" value="362"/>
        </lane>
    </edge>
    <edge id=":110_0" function="internal">
        <lane id=":110_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.31" width="4.00" shape="102.75,330.66 79.44,330.65">
            <param key="signalID" value="369 364"/>
        </lane>
    </edge>
    <edge id=":110_1" function="internal">
        <lane id=":110_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.98" length="7.02" width="4.00" shape="102.75,330.66 101.28,330.62 99.89,330.51 98.58,330.33 97.35,330.07 96.20,329.74 95.85,329.61">
            <param key="signalID" value="369 364"/>
        </lane>
    </edge>
    <edge id=":110_6" function="internal">
        <lane id=":110_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.98" length="15.39" width="4.00" shape="95.85,329.61 95.13,329.33 94.14,328.86 93.23,328.30 92.39,327.68 91.64,326.98 90.97,326.21 90.37,325.36 89.86,324.44 89.42,323.44 89.06,322.38 88.79,321.24 88.59,320.02 88.47,318.73 88.43,317.37">
            <param key="signalID" value="369 364"/>
        </lane>
    </edge>
    <edge id=":110_2" function="internal">
        <lane id=":110_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.51" length="15.92" width="4.00" shape="92.43,317.37 92.46,318.32 92.54,319.22 92.69,320.07 92.89,320.87 93.14,321.62 93.46,322.31 93.83,322.95 94.26,323.55 94.74,324.09 95.29,324.58 95.89,325.01 96.55,325.40 97.26,325.73 98.03,326.02 98.86,326.25 99.75,326.43 100.69,326.56 101.69,326.63 102.75,326.66">
            <param key="signalID" value="370 376"/>
        </lane>
    </edge>
    <edge id=":110_3" function="internal">
        <lane id=":110_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.75" length="21.32" width="4.00" shape="92.43,317.37 92.39,318.73 92.29,320.02 92.11,321.23 91.85,322.37 91.53,323.44 91.13,324.43 90.66,325.35 90.13,326.20 89.51,326.97 88.83,327.67 88.07,328.30 87.25,328.85 86.35,329.33 85.38,329.73 84.33,330.06 83.22,330.32 82.03,330.50 80.77,330.61 79.44,330.65">
            <param key="signalID" value="371 376"/>
        </lane>
    </edge>
    <edge id=":110_4" function="internal">
        <lane id=":110_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.23" length="14.82" width="4.00" shape="79.44,326.65 80.36,326.62 81.23,326.55 82.05,326.42 82.83,326.24 83.55,326.01 84.22,325.73 84.84,325.39 85.42,325.01 85.94,324.57 86.41,324.08 86.84,323.54 87.21,322.95 87.53,322.31 87.81,321.61 88.03,320.87 88.21,320.07 88.33,319.22 88.40,318.32 88.43,317.37">
            <param key="signalID" value="370"/>
        </lane>
    </edge>
    <edge id=":110_5" function="internal">
        <lane id=":110_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.31" width="4.00" shape="79.44,326.65 102.75,326.66">
            <param key="signalID" value="369 371"/>
        </lane>
    </edge>
    <edge id=":143_0" function="internal">
        <lane id=":143_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.21" length="14.73" width="4.00" shape="334.77,11.16 334.74,10.22 334.67,9.33 334.54,8.50 334.37,7.71 334.15,6.97 333.87,6.29 333.55,5.65 333.17,5.07 332.75,4.54 332.28,4.06 331.75,3.62 331.18,3.24 330.56,2.91 329.89,2.63 329.17,2.41 328.39,2.23 327.57,2.10 326.70,2.03 325.78,2.00">
            <param key="signalID" value="372"/>
        </lane>
    </edge>
    <edge id=":143_1" function="internal">
        <lane id=":143_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="21.25" width="4.00" shape="334.77,11.16 334.81,9.81 334.91,8.54 335.09,7.33 335.34,6.20 335.67,5.15 336.07,4.16 336.53,3.25 337.07,2.41 337.69,1.65 338.37,0.95 339.13,0.33 339.96,-0.21 340.86,-0.69 341.84,-1.09 342.88,-1.42 344.00,-1.67 345.19,-1.85 346.45,-1.96 347.79,-2.00">
            <param key="signalID" value="372"/>
        </lane>
    </edge>
    <edge id=":143_2" function="internal">
        <lane id=":143_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.21" length="14.75" width="4.00" shape="347.79,2.00 346.87,2.03 345.99,2.10 345.17,2.23 344.39,2.41 343.67,2.63 342.99,2.91 342.37,3.24 341.79,3.62 341.27,4.06 340.79,4.54 340.37,5.07 339.99,5.65 339.67,6.29 339.39,6.97 339.17,7.71 338.99,8.49 338.87,9.33 338.79,10.22 338.77,11.16">
            <param key="signalID" value="374"/>
        </lane>
    </edge>
    <edge id=":143_3" function="internal">
        <lane id=":143_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.01" width="4.00" shape="347.79,2.00 325.78,2.00">
            <param key="signalID" value="374"/>
        </lane>
    </edge>
    <edge id=":143_4" function="internal">
        <lane id=":143_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.01" width="4.00" shape="325.78,-2.00 347.79,-2.00">
            <param key="signalID" value="373 367"/>
        </lane>
    </edge>
    <edge id=":143_5" function="internal">
        <lane id=":143_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="6.38" width="4.00" shape="325.78,-2.00 327.11,-1.96 328.37,-1.85 329.56,-1.67 330.67,-1.42 331.71,-1.09 332.04,-0.96">
            <param key="signalID" value="373 367"/>
        </lane>
    </edge>
    <edge id=":143_6" function="internal">
        <lane id=":143_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="14.83" width="4.00" shape="332.04,-0.96 332.69,-0.69 333.59,-0.21 334.41,0.33 335.17,0.95 335.85,1.65 336.46,2.41 337.00,3.25 337.47,4.16 337.87,5.14 338.19,6.20 338.44,7.33 338.62,8.53 338.73,9.81 338.77,11.16">
            <param key="signalID" value="373 367"/>
        </lane>
    </edge>
    <edge id=":15.13_0" function="internal">
        <lane id=":15.13_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.10" width="4.00" shape="-1.97,318.65 -1.97,318.65"/>
    </edge>
    <edge id=":15.13_1" function="internal">
        <lane id=":15.13_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.10" width="4.00" shape="2.03,318.65 2.03,318.65"/>
    </edge>
    <edge id=":171_0" function="internal">
        <lane id=":171_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.25" length="14.90" width="4.00" shape="101.45,273.11 100.53,273.14 99.65,273.21 98.83,273.34 98.06,273.52 97.33,273.76 96.66,274.04 96.04,274.38 95.46,274.77 94.94,275.21 94.46,275.70 94.04,276.24 93.66,276.84 93.34,277.49 93.06,278.19 92.84,278.94 92.67,279.74 92.54,280.60 92.47,281.50 92.44,282.46">
            <param key="signalID" value="377 393"/>
        </lane>
    </edge>
    <edge id=":171_1" function="internal">
        <lane id=":171_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.64" length="20.82" width="4.00" shape="101.45,273.11 100.12,273.07 98.85,272.97 97.66,272.79 96.55,272.55 95.50,272.23 94.53,271.85 93.63,271.39 92.80,270.87 92.04,270.27 91.36,269.60 90.75,268.87 90.20,268.06 89.74,267.19 89.34,266.24 89.02,265.22 88.76,264.14 88.58,262.98 88.48,261.76 88.44,260.46">
            <param key="signalID" value="375 393"/>
        </lane>
    </edge>
    <edge id=":171_2" function="internal">
        <lane id=":171_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.11" length="14.33" width="4.00" shape="92.44,260.46 92.46,261.35 92.54,262.19 92.66,262.98 92.84,263.72 93.06,264.41 93.34,265.06 93.66,265.66 94.04,266.21 94.46,266.71 94.94,267.17 95.46,267.58 96.03,267.93 96.66,268.25 97.33,268.51 98.06,268.73 98.83,268.89 99.65,269.01 100.53,269.09 101.45,269.11">
            <param key="signalID" value="377 391"/>
        </lane>
    </edge>
    <edge id=":171_3" function="internal">
        <lane id=":171_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.00" width="4.00" shape="92.44,260.46 92.44,282.46">
            <param key="signalID" value="375 391"/>
        </lane>
    </edge>
    <edge id=":171_4" function="internal">
        <lane id=":171_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.00" width="4.00" shape="88.44,282.46 88.44,260.46">
            <param key="signalID" value="376 370"/>
        </lane>
    </edge>
    <edge id=":171_5" function="internal">
        <lane id=":171_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.77" length="6.59" width="4.00" shape="88.44,282.46 88.48,281.09 88.58,279.80 88.77,278.58 89.02,277.43 89.34,276.36 89.49,275.99">
            <param key="signalID" value="376 370"/>
        </lane>
    </edge>
    <edge id=":171_6" function="internal">
        <lane id=":171_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.77" length="14.80" width="4.00" shape="89.49,275.99 89.74,275.36 90.21,274.43 90.75,273.58 91.36,272.81 92.05,272.10 92.80,271.48 93.63,270.92 94.53,270.44 95.51,270.03 96.55,269.70 97.67,269.44 98.86,269.26 100.12,269.15 101.45,269.11">
            <param key="signalID" value="376 370"/>
        </lane>
    </edge>
    <edge id=":194_0" function="internal">
        <lane id=":194_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.31" length="15.12" width="4.00" shape="334.85,142.96 334.82,141.99 334.75,141.06 334.62,140.19 334.44,139.38 334.22,138.61 333.94,137.90 333.61,137.24 333.23,136.64 332.80,136.08 332.32,135.58 331.79,135.14 331.21,134.74 330.58,134.40 329.90,134.11 329.16,133.87 328.38,133.69 327.55,133.56 326.66,133.48 325.73,133.45">
            <param key="signalID" value="379"/>
        </lane>
    </edge>
    <edge id=":194_1" function="internal">
        <lane id=":194_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.51" width="4.00" shape="334.85,142.96 334.83,119.45">
            <param key="signalID" value="380 379"/>
        </lane>
    </edge>
    <edge id=":194_2" function="internal">
        <lane id=":194_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.51" width="4.00" shape="338.83,119.45 338.85,142.96">
            <param key="signalID" value="372 380"/>
        </lane>
    </edge>
    <edge id=":194_3" function="internal">
        <lane id=":194_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.89" length="6.89" width="4.00" shape="338.83,119.45 338.79,120.88 338.69,122.24 338.51,123.52 338.25,124.72 337.93,125.85 337.78,126.22">
            <param key="signalID" value="372 380"/>
        </lane>
    </edge>
    <edge id=":194_6" function="internal">
        <lane id=":194_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.89" length="15.11" width="4.00" shape="337.78,126.22 337.53,126.89 337.06,127.86 336.51,128.76 335.89,129.57 335.21,130.31 334.44,130.97 333.61,131.55 332.70,132.05 331.72,132.48 330.67,132.83 329.54,133.10 328.34,133.29 327.07,133.41 325.73,133.45">
            <param key="signalID" value="372 380"/>
        </lane>
    </edge>
    <edge id=":194_4" function="internal">
        <lane id=":194_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.40" length="15.51" width="4.00" shape="325.73,129.45 326.66,129.42 327.55,129.34 328.38,129.20 329.16,129.01 329.89,128.76 330.57,128.45 331.20,128.09 331.78,127.68 332.31,127.21 332.79,126.68 333.22,126.10 333.60,125.46 333.92,124.77 334.20,124.02 334.43,123.22 334.60,122.36 334.73,121.45 334.81,120.48 334.83,119.45">
            <param key="signalID" value="385 378"/>
        </lane>
    </edge>
    <edge id=":194_5" function="internal">
        <lane id=":194_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.81" length="21.61" width="4.00" shape="325.73,129.45 327.07,129.49 328.35,129.60 329.54,129.79 330.67,130.05 331.72,130.39 332.71,130.80 333.61,131.28 334.45,131.84 335.21,132.48 335.90,133.19 336.52,133.98 337.07,134.84 337.54,135.77 337.94,136.78 338.27,137.87 338.52,139.03 338.70,140.26 338.81,141.57 338.85,142.96">
            <param key="signalID" value="385 378"/>
        </lane>
    </edge>
    <edge id=":20.15_0" function="internal">
        <lane id=":20.15_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.36" width="4.00" shape="-1.93,11.16 -1.93,10.79"/>
    </edge>
    <edge id=":20.15_1" function="internal">
        <lane id=":20.15_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.36" width="4.00" shape="2.07,10.79 2.06,10.82 2.06,10.85 2.06,10.87 2.06,10.89 2.06,10.91 2.06,10.92 2.06,10.94 2.06,10.95 2.06,10.97 2.06,10.98 2.06,11.00 2.07,11.01 2.07,11.03 2.07,11.04 2.07,11.06 2.07,11.08 2.07,11.10 2.07,11.13 2.07,11.16"/>
    </edge>
    <edge id=":222_0" function="internal">
        <lane id=":222_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.34" length="15.22" width="4.00" shape="334.93,282.19 334.90,281.26 334.82,280.39 334.69,279.56 334.50,278.78 334.26,278.05 333.96,277.38 333.61,276.75 333.21,276.17 332.75,275.65 332.24,275.17 331.67,274.75 331.05,274.37 330.38,274.04 329.66,273.77 328.88,273.54 328.04,273.37 327.16,273.24 326.21,273.17 325.22,273.14">
            <param key="signalID" value="361 383"/>
        </lane>
    </edge>
    <edge id=":222_1" function="internal">
        <lane id=":222_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.61" width="4.00" shape="334.93,282.19 334.92,259.58">
            <param key="signalID" value="361 383"/>
        </lane>
    </edge>
    <edge id=":222_2" function="internal">
        <lane id=":222_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.61" width="4.00" shape="338.92,259.58 338.93,282.19">
            <param key="signalID" value="389 382"/>
        </lane>
    </edge>
    <edge id=":222_3" function="internal">
        <lane id=":222_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.92" length="6.55" width="4.00" shape="338.92,259.58 338.88,260.97 338.77,262.28 338.58,263.52 338.32,264.69 337.97,265.78 337.88,266.01">
            <param key="signalID" value="389 382"/>
        </lane>
    </edge>
    <edge id=":222_6" function="internal">
        <lane id=":222_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.92" length="15.57" width="4.00" shape="337.88,266.01 337.56,266.79 337.06,267.73 336.49,268.60 335.85,269.38 335.13,270.10 334.33,270.74 333.46,271.30 332.51,271.79 331.48,272.20 330.38,272.54 329.21,272.80 327.95,272.99 326.62,273.10 325.22,273.14">
            <param key="signalID" value="389 382"/>
        </lane>
    </edge>
    <edge id=":222_4" function="internal">
        <lane id=":222_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.43" length="15.63" width="4.00" shape="325.22,269.14 326.21,269.11 327.16,269.03 328.04,268.90 328.88,268.72 329.66,268.48 330.38,268.19 331.05,267.84 331.67,267.45 332.24,267.00 332.75,266.49 333.20,265.94 333.61,265.33 333.96,264.67 334.25,263.95 334.49,263.18 334.68,262.36 334.81,261.49 334.89,260.56 334.92,259.58">
            <param key="signalID" value="395 381"/>
        </lane>
    </edge>
    <edge id=":222_5" function="internal">
        <lane id=":222_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.84" length="21.71" width="4.00" shape="325.22,269.14 326.62,269.18 327.95,269.28 329.21,269.47 330.38,269.72 331.48,270.04 332.51,270.44 333.46,270.91 334.33,271.45 335.13,272.07 335.85,272.76 336.50,273.51 337.07,274.35 337.56,275.25 337.98,276.23 338.32,277.27 338.59,278.39 338.78,279.59 338.89,280.85 338.93,282.19">
            <param key="signalID" value="395 381"/>
        </lane>
    </edge>
    <edge id=":255_0" function="internal">
        <lane id=":255_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.14" length="14.47" width="4.00" shape="101.48,133.47 100.56,133.49 99.68,133.57 98.86,133.69 98.08,133.86 97.36,134.08 96.68,134.35 96.06,134.67 95.48,135.03 94.96,135.45 94.48,135.91 94.06,136.42 93.69,136.98 93.36,137.59 93.09,138.25 92.86,138.96 92.69,139.72 92.56,140.52 92.49,141.38 92.46,142.28">
            <param key="signalID" value="378 385"/>
        </lane>
    </edge>
    <edge id=":255_1" function="internal">
        <lane id=":255_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.74" length="21.27" width="4.00" shape="101.48,133.47 100.15,133.43 98.88,133.32 97.69,133.14 96.57,132.89 95.53,132.56 94.55,132.16 93.65,131.68 92.82,131.13 92.07,130.51 91.38,129.82 90.77,129.05 90.23,128.21 89.76,127.30 89.36,126.31 89.04,125.25 88.78,124.12 88.60,122.91 88.50,121.63 88.46,120.28">
            <param key="signalID" value="378 384"/>
        </lane>
    </edge>
    <edge id=":255_2" function="internal">
        <lane id=":255_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.22" length="14.78" width="4.00" shape="92.46,120.28 92.48,121.22 92.56,122.11 92.68,122.95 92.86,123.74 93.08,124.48 93.36,125.17 93.68,125.80 94.06,126.39 94.48,126.92 94.96,127.41 95.48,127.84 96.06,128.22 96.68,128.55 97.36,128.83 98.08,129.06 98.86,129.24 99.68,129.37 100.56,129.44 101.48,129.47">
            <param key="signalID" value="368 385"/>
        </lane>
    </edge>
    <edge id=":255_3" function="internal">
        <lane id=":255_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.00" width="4.00" shape="92.46,120.28 92.46,142.28">
            <param key="signalID" value="368 384"/>
        </lane>
    </edge>
    <edge id=":255_4" function="internal">
        <lane id=":255_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.00" width="4.00" shape="88.46,142.28 88.46,120.28">
            <param key="signalID" value="390 386"/>
        </lane>
    </edge>
    <edge id=":255_5" function="internal">
        <lane id=":255_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.67" length="6.32" width="4.00" shape="88.46,142.28 88.50,140.97 88.60,139.72 88.79,138.55 89.04,137.45 89.36,136.43 89.50,136.09">
            <param key="signalID" value="390 386"/>
        </lane>
    </edge>
    <edge id=":255_6" function="internal">
        <lane id=":255_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.67" length="14.64" width="4.00" shape="89.50,136.09 89.76,135.47 90.23,134.58 90.77,133.76 91.38,133.02 92.07,132.34 92.83,131.74 93.65,131.21 94.56,130.75 95.53,130.36 96.58,130.04 97.69,129.79 98.88,129.61 100.15,129.51 101.48,129.47">
            <param key="signalID" value="390 386"/>
        </lane>
    </edge>
    <edge id=":26_0" function="internal">
        <lane id=":26_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.60" width="4.00" shape="348.29,330.61 325.69,330.62">
            <param key="signalID" value="362"/>
        </lane>
    </edge>
    <edge id=":26_1" function="internal">
        <lane id=":26_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="6.63" width="4.00" shape="348.29,330.61 346.92,330.58 345.63,330.47 344.41,330.29 343.27,330.05 342.20,329.73 341.78,329.56">
            <param key="signalID" value="362"/>
        </lane>
    </edge>
    <edge id=":26_6" function="internal">
        <lane id=":26_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="14.57" width="4.00" shape="341.78,329.56 341.20,329.34 340.28,328.88 339.43,328.35 338.65,327.74 337.95,327.07 337.32,326.33 336.76,325.51 336.28,324.63 335.88,323.67 335.54,322.64 335.28,321.54 335.10,320.37 334.99,319.13 334.95,317.82">
            <param key="signalID" value="362"/>
        </lane>
    </edge>
    <edge id=":26_2" function="internal">
        <lane id=":26_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.20" length="14.71" width="4.00" shape="338.95,317.82 338.98,318.72 339.05,319.57 339.18,320.38 339.37,321.13 339.60,321.84 339.88,322.50 340.22,323.11 340.61,323.67 341.05,324.18 341.54,324.64 342.08,325.05 342.68,325.42 343.32,325.74 344.02,326.00 344.77,326.22 345.57,326.39 346.43,326.51 347.33,326.59 348.29,326.61">
            <param key="signalID" value="383 361"/>
        </lane>
    </edge>
    <edge id=":26_3" function="internal">
        <lane id=":26_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.71" length="21.15" width="4.00" shape="338.95,317.82 338.91,319.13 338.80,320.37 338.62,321.54 338.36,322.64 338.03,323.67 337.63,324.62 337.15,325.51 336.60,326.33 335.98,327.07 335.28,327.74 334.51,328.35 333.66,328.88 332.75,329.34 331.75,329.73 330.69,330.05 329.55,330.30 328.34,330.48 327.05,330.58 325.69,330.62">
            <param key="signalID" value="383 360"/>
        </lane>
    </edge>
    <edge id=":26_4" function="internal">
        <lane id=":26_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.19" length="14.66" width="4.00" shape="325.69,326.62 326.64,326.60 327.54,326.52 328.38,326.40 329.18,326.23 329.92,326.01 330.62,325.74 331.26,325.42 331.85,325.06 332.39,324.64 332.87,324.18 333.31,323.67 333.70,323.11 334.03,322.50 334.31,321.84 334.54,321.13 334.72,320.38 334.85,319.58 334.92,318.72 334.95,317.82">
            <param key="signalID" value="361"/>
        </lane>
    </edge>
    <edge id=":26_5" function="internal">
        <lane id=":26_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.60" width="4.00" shape="325.69,326.62 348.29,326.61">
            <param key="signalID" value="360"/>
        </lane>
    </edge>
    <edge id=":278_0" function="internal">
        <lane id=":278_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.20" length="14.71" width="4.00" shape="334.89,208.03 334.86,207.11 334.79,206.25 334.66,205.43 334.48,204.66 334.25,203.94 333.97,203.27 333.64,202.65 333.26,202.08 332.83,201.56 332.34,201.09 331.81,200.67 331.22,200.30 330.59,199.98 329.90,199.71 329.16,199.48 328.37,199.31 327.53,199.19 326.64,199.11 325.70,199.09">
            <param key="signalID" value="382 389"/>
        </lane>
    </edge>
    <edge id=":278_1" function="internal">
        <lane id=":278_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.09" width="4.00" shape="334.89,208.03 334.87,184.94">
            <param key="signalID" value="382 388 389"/>
        </lane>
    </edge>
    <edge id=":278_2" function="internal">
        <lane id=":278_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.09" width="4.00" shape="338.87,184.94 338.89,208.03">
            <param key="signalID" value="379 388"/>
        </lane>
    </edge>
    <edge id=":278_3" function="internal">
        <lane id=":278_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.93" length="6.94" width="4.00" shape="338.87,184.94 338.83,186.39 338.73,187.76 338.54,189.05 338.29,190.27 337.96,191.40 337.82,191.76">
            <param key="signalID" value="379 388"/>
        </lane>
    </edge>
    <edge id=":278_6" function="internal">
        <lane id=":278_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.93" length="15.23" width="4.00" shape="337.82,191.76 337.56,192.46 337.09,193.44 336.54,194.34 335.92,195.17 335.23,195.91 334.46,196.58 333.62,197.17 332.71,197.68 331.72,198.11 330.66,198.46 329.53,198.74 328.33,198.93 327.05,199.05 325.70,199.09">
            <param key="signalID" value="379 388"/>
        </lane>
    </edge>
    <edge id=":278_4" function="internal">
        <lane id=":278_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.45" length="15.68" width="4.00" shape="325.70,195.09 326.64,195.06 327.53,194.98 328.37,194.84 329.16,194.64 329.89,194.39 330.58,194.08 331.21,193.71 331.80,193.29 332.33,192.81 332.81,192.28 333.25,191.69 333.63,191.04 333.96,190.34 334.24,189.58 334.47,188.76 334.64,187.89 334.77,186.96 334.85,185.98 334.87,184.94">
            <param key="signalID" value="387 392"/>
        </lane>
    </edge>
    <edge id=":278_5" function="internal">
        <lane id=":278_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="21.20" width="4.00" shape="325.70,195.09 327.05,195.13 328.33,195.23 329.53,195.41 330.67,195.66 331.73,195.98 332.71,196.38 333.62,196.84 334.46,197.38 335.23,197.99 335.93,198.67 336.55,199.42 337.10,200.25 337.57,201.14 337.97,202.11 338.30,203.15 338.56,204.26 338.74,205.45 338.85,206.70 338.89,208.03">
            <param key="signalID" value="387 392"/>
        </lane>
    </edge>
    <edge id=":3.13_0" function="internal">
        <lane id=":3.13_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.10" width="4.00" shape="11.09,330.63 11.09,330.63">
            <param key="signalID" value="371"/>
        </lane>
    </edge>
    <edge id=":3.13_1" function="internal">
        <lane id=":3.13_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.10" width="4.00" shape="11.09,326.63 11.09,326.63"/>
    </edge>
    <edge id=":306_0" function="internal">
        <lane id=":306_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.30" length="15.09" width="4.00" shape="101.48,199.20 100.56,199.23 99.68,199.31 98.85,199.44 98.08,199.63 97.35,199.86 96.68,200.16 96.05,200.50 95.48,200.90 94.95,201.35 94.48,201.85 94.05,202.41 93.68,203.02 93.35,203.68 93.08,204.40 92.85,205.17 92.68,205.99 92.55,206.86 92.48,207.79 92.45,208.77">
            <param key="signalID" value="392 387"/>
        </lane>
    </edge>
    <edge id=":306_1" function="internal">
        <lane id=":306_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.61" length="20.66" width="4.00" shape="101.48,199.20 100.15,199.17 98.88,199.06 97.69,198.89 96.57,198.65 95.52,198.34 94.55,197.96 93.65,197.52 92.82,197.00 92.06,196.41 91.37,195.76 90.76,195.04 90.22,194.24 89.75,193.38 89.35,192.45 89.03,191.45 88.77,190.39 88.59,189.25 88.49,188.04 88.45,186.77">
            <param key="signalID" value="390 387"/>
        </lane>
    </edge>
    <edge id=":306_2" function="internal">
        <lane id=":306_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.06" length="14.17" width="4.00" shape="92.45,186.77 92.47,187.63 92.55,188.45 92.67,189.22 92.85,189.95 93.07,190.63 93.35,191.26 93.67,191.84 94.05,192.38 94.47,192.87 94.95,193.31 95.48,193.71 96.05,194.06 96.68,194.36 97.35,194.62 98.08,194.83 98.85,194.99 99.68,195.11 100.55,195.18 101.48,195.20">
            <param key="signalID" value="386 392"/>
        </lane>
    </edge>
    <edge id=":306_3" function="internal">
        <lane id=":306_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.00" width="4.00" shape="92.45,186.77 92.45,208.77">
            <param key="signalID" value="386 390"/>
        </lane>
    </edge>
    <edge id=":306_4" function="internal">
        <lane id=":306_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.00" width="4.00" shape="88.45,208.77 88.45,186.77">
            <param key="signalID" value="375 391"/>
        </lane>
    </edge>
    <edge id=":306_5" function="internal">
        <lane id=":306_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.81" length="6.69" width="4.00" shape="88.45,208.77 88.49,207.38 88.59,206.06 88.78,204.82 89.03,203.66 89.35,202.57 89.50,202.20">
            <param key="signalID" value="375 391"/>
        </lane>
    </edge>
    <edge id=":306_6" function="internal">
        <lane id=":306_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.81" length="14.89" width="4.00" shape="89.50,202.20 89.75,201.56 90.22,200.62 90.76,199.75 91.37,198.96 92.06,198.25 92.82,197.61 93.65,197.04 94.55,196.56 95.52,196.14 96.57,195.80 97.69,195.54 98.88,195.35 100.14,195.24 101.48,195.20">
            <param key="signalID" value="375 391"/>
        </lane>
    </edge>
    <edge id=":332_0" function="internal">
        <lane id=":332_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.25" length="14.86" width="4.00" shape="154.08,282.41 154.05,281.46 153.98,280.56 153.85,279.71 153.68,278.91 153.45,278.17 153.17,277.47 152.85,276.83 152.47,276.24 152.05,275.70 151.57,275.21 151.05,274.77 150.47,274.38 149.85,274.05 149.17,273.76 148.45,273.53 147.67,273.35 146.85,273.22 145.97,273.15 145.05,273.12">
            <param key="signalID" value="363 394"/>
        </lane>
    </edge>
    <edge id=":332_1" function="internal">
        <lane id=":332_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.78" length="21.46" width="4.00" shape="154.08,282.41 154.11,281.05 154.22,279.76 154.40,278.55 154.66,277.40 154.98,276.34 155.38,275.34 155.86,274.42 156.40,273.57 157.02,272.80 157.71,272.10 158.48,271.48 159.32,270.92 160.23,270.44 161.21,270.04 162.27,269.71 163.40,269.45 164.60,269.27 165.88,269.16 167.23,269.12">
            <param key="signalID" value="363 394"/>
        </lane>
    </edge>
    <edge id=":332_2" function="internal">
        <lane id=":332_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.26" length="14.96" width="4.00" shape="167.23,273.12 166.29,273.15 165.40,273.22 164.56,273.35 163.78,273.53 163.04,273.76 162.36,274.05 161.72,274.38 161.14,274.77 160.61,275.20 160.13,275.69 159.70,276.23 159.32,276.82 158.99,277.47 158.71,278.16 158.48,278.91 158.30,279.71 158.18,280.55 158.10,281.46 158.08,282.41">
            <param key="signalID" value="381 395"/>
        </lane>
    </edge>
    <edge id=":332_3" function="internal">
        <lane id=":332_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.18" width="4.00" shape="167.23,273.12 145.05,273.12">
            <param key="signalID" value="381 395"/>
        </lane>
    </edge>
    <edge id=":332_4" function="internal">
        <lane id=":332_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="22.18" width="4.00" shape="145.05,269.12 167.23,269.12">
            <param key="signalID" value="393 377"/>
        </lane>
    </edge>
    <edge id=":332_5" function="internal">
        <lane id=":332_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.76" length="6.37" width="4.00" shape="145.05,269.12 146.38,269.16 147.65,269.27 148.84,269.45 149.95,269.71 151.00,270.04 151.29,270.16">
            <param key="signalID" value="393 377"/>
        </lane>
    </edge>
    <edge id=":332_6" function="internal">
        <lane id=":332_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.76" length="14.98" width="4.00" shape="151.29,270.16 151.97,270.45 152.87,270.92 153.70,271.48 154.46,272.10 155.15,272.80 155.76,273.58 156.30,274.42 156.77,275.34 157.17,276.34 157.50,277.40 157.75,278.54 157.93,279.76 158.04,281.05 158.08,282.41">
            <param key="signalID" value="393 377"/>
        </lane>
    </edge>
    <edge id=":5.20_0" function="internal">
        <lane id=":5.20_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.34" width="4.00" shape="10.22,2.07 9.88,2.07">
            <param key="signalID" value="366"/>
        </lane>
    </edge>
    <edge id=":5.20_1" function="internal">
        <lane id=":5.20_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.33" width="4.00" shape="9.88,-1.93 10.22,-1.93"/>
    </edge>
    <edge id=":54_0" function="internal">
        <lane id=":54_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.12" width="4.00" shape="168.14,330.65 145.02,330.66">
            <param key="signalID" value="360 365"/>
        </lane>
    </edge>
    <edge id=":54_1" function="internal">
        <lane id=":54_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.89" length="6.89" width="4.00" shape="168.14,330.65 166.71,330.61 165.35,330.51 164.07,330.32 162.87,330.07 161.74,329.75 161.36,329.60">
            <param key="signalID" value="360 365"/>
        </lane>
    </edge>
    <edge id=":54_6" function="internal">
        <lane id=":54_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.89" length="15.07" width="4.00" shape="161.36,329.60 160.70,329.35 159.73,328.88 158.83,328.34 158.02,327.72 157.28,327.03 156.62,326.27 156.04,325.44 155.54,324.54 155.11,323.56 154.76,322.51 154.48,321.39 154.29,320.20 154.17,318.93 154.13,317.59">
            <param key="signalID" value="360 365"/>
        </lane>
    </edge>
    <edge id=":54_2" function="internal">
        <lane id=":54_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.40" length="15.48" width="4.00" shape="158.13,317.59 158.16,318.52 158.24,319.39 158.38,320.22 158.58,321.00 158.83,321.73 159.13,322.41 159.49,323.04 159.91,323.61 160.38,324.14 160.91,324.62 161.49,325.04 162.13,325.42 162.82,325.75 163.57,326.02 164.37,326.25 165.23,326.42 166.15,326.55 167.12,326.62 168.14,326.65">
            <param key="signalID" value="394 363"/>
        </lane>
    </edge>
    <edge id=":54_3" function="internal">
        <lane id=":54_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.73" length="21.25" width="4.00" shape="158.13,317.59 158.10,318.93 157.99,320.19 157.81,321.39 157.56,322.51 157.23,323.56 156.83,324.54 156.36,325.45 155.81,326.28 155.20,327.04 154.51,327.73 153.74,328.34 152.91,328.89 152.00,329.36 151.02,329.75 149.97,330.08 148.84,330.33 147.64,330.52 146.37,330.62 145.02,330.66">
            <param key="signalID" value="394 364"/>
        </lane>
    </edge>
    <edge id=":54_4" function="internal">
        <lane id=":54_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.21" length="14.75" width="4.00" shape="145.02,326.66 145.95,326.63 146.84,326.56 147.67,326.43 148.46,326.26 149.19,326.03 149.87,325.76 150.50,325.43 151.08,325.05 151.61,324.63 152.09,324.15 152.52,323.62 152.90,323.04 153.23,322.42 153.50,321.74 153.73,321.01 153.91,320.23 154.03,319.40 154.11,318.52 154.13,317.59">
            <param key="signalID" value="363"/>
        </lane>
    </edge>
    <edge id=":54_5" function="internal">
        <lane id=":54_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="23.12" width="4.00" shape="145.02,326.66 168.14,326.65">
            <param key="signalID" value="365 364"/>
        </lane>
    </edge>
    <edge id=":7.14_0" function="internal">
        <lane id=":7.14_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.33" width="4.00" shape="384.32,2.00 383.98,2.00"/>
    </edge>
    <edge id=":7.14_1" function="internal">
        <lane id=":7.14_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.33" width="4.00" shape="383.98,-2.00 384.32,-2.00">
            <param key="signalID" value="374"/>
        </lane>
    </edge>
    <edge id=":8.11_0" function="internal">
        <lane id=":8.11_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.30" width="4.00" shape="392.44,318.91 392.44,318.61"/>
    </edge>
    <edge id=":8.11_1" function="internal">
        <lane id=":8.11_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.31" width="4.00" shape="396.44,318.61 396.44,318.91"/>
    </edge>
    <edge id=":8.14_0" function="internal">
        <lane id=":8.14_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.10" width="4.00" shape="396.41,10.07 396.41,10.07"/>
    </edge>
    <edge id=":8.14_1" function="internal">
        <lane id=":8.14_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="0.10" width="4.00" shape="392.41,10.07 392.41,10.07"/>
    </edge>
    <edge id=":87_0" function="internal">
        <lane id=":87_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.28" length="15.00" width="4.00" shape="101.68,2.02 100.74,2.05 99.85,2.12 99.00,2.25 98.21,2.43 97.48,2.66 96.79,2.95 96.15,3.28 95.56,3.67 95.03,4.11 94.55,4.59 94.11,5.13 93.73,5.73 93.40,6.37 93.12,7.06 92.89,7.81 92.71,8.61 92.58,9.46 92.51,10.36 92.48,11.31">
            <param key="signalID" value="367 373"/>
        </lane>
    </edge>
    <edge id=":87_1" function="internal">
        <lane id=":87_1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="21.98" width="4.00" shape="101.68,2.02 79.70,2.03">
            <param key="signalID" value="373 367"/>
        </lane>
    </edge>
    <edge id=":87_2" function="internal">
        <lane id=":87_2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="21.98" width="4.00" shape="79.70,-1.97 101.68,-1.98">
            <param key="signalID" value="366"/>
        </lane>
    </edge>
    <edge id=":87_3" function="internal">
        <lane id=":87_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.71" length="6.26" width="4.00" shape="79.70,-1.97 81.01,-1.93 82.25,-1.82 83.42,-1.64 84.51,-1.38 85.54,-1.05 85.83,-0.93">
            <param key="signalID" value="366"/>
        </lane>
    </edge>
    <edge id=":87_6" function="internal">
        <lane id=":87_6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.71" length="14.89" width="4.00" shape="85.83,-0.93 86.50,-0.65 87.38,-0.17 88.20,0.38 88.94,1.01 89.61,1.71 90.22,2.48 90.75,3.32 91.21,4.24 91.60,5.24 91.91,6.30 92.16,7.45 92.34,8.66 92.44,9.95 92.48,11.31">
            <param key="signalID" value="366"/>
        </lane>
    </edge>
    <edge id=":87_4" function="internal">
        <lane id=":87_4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="8.19" length="14.66" width="4.00" shape="88.48,11.31 88.46,10.36 88.38,9.46 88.26,8.61 88.09,7.81 87.87,7.07 87.61,6.37 87.29,5.73 86.92,5.14 86.51,4.60 86.05,4.11 85.54,3.67 84.98,3.29 84.37,2.95 83.71,2.67 83.01,2.44 82.26,2.26 81.45,2.13 80.60,2.06 79.70,2.03">
            <param key="signalID" value="368 384"/>
        </lane>
    </edge>
    <edge id=":87_5" function="internal">
        <lane id=":87_5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="9.79" length="21.49" width="4.00" shape="88.48,11.31 88.52,9.95 88.63,8.66 88.81,7.44 89.07,6.30 89.40,5.24 89.80,4.24 90.27,3.32 90.82,2.48 91.44,1.70 92.14,1.00 92.91,0.38 93.75,-0.18 94.66,-0.65 95.65,-1.06 96.71,-1.39 97.84,-1.65 99.05,-1.83 100.33,-1.94 101.68,-1.98">
            <param key="signalID" value="368 384"/>
        </lane>
    </edge>

    <edge id="-0" from="11.0" to="26" priority="1" type="driving" shape="384.65,328.59 348.29,328.61">
        <lane id="-0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="36.21" width="4.00" shape="384.50,330.59 348.29,330.61" type="driving"/>
    </edge>
    <edge id="-1" from="26" to="54" priority="1" type="driving" shape="325.69,328.62 290.64,328.64 168.14,328.65">
        <lane id="-1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="157.55" width="4.00" shape="325.69,330.62 290.64,330.64 168.14,330.65" type="driving"/>
    </edge>
    <edge id="-10" from="332" to="222" priority="1" type="driving" shape="167.23,271.12 325.22,271.14">
        <lane id="-10_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="157.99" width="4.00" shape="167.23,269.12 325.22,269.14" type="driving"/>
    </edge>
    <edge id="-11" from="11.0" to="8.11" priority="1" type="driving" shape="384.65,328.59 385.68,328.59 387.66,328.36 389.54,327.68 391.21,326.59 391.90,325.95 393.12,324.37 393.96,322.56 394.39,320.61 394.44,319.64 394.44,318.76">
        <lane id="-11_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="12.34" width="4.00" shape="384.80,326.59 385.56,326.59 387.20,326.40 388.64,325.88 389.97,325.01 390.42,324.60 391.40,323.32 392.05,321.92 392.40,320.34 392.44,319.59 392.44,318.91" type="driving"/>
    </edge>
    <edge id="-12" from="255" to="194" priority="1" type="driving" shape="101.48,131.47 325.73,131.45">
        <lane id="-12_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="224.25" width="4.00" shape="101.48,129.47 325.73,129.45" type="driving"/>
    </edge>
    <edge id="-13" from="15.13" to="3.13" priority="1" type="driving" shape="0.03,318.65 0.03,320.03 0.27,322.01 0.99,323.88 2.13,325.51 2.81,326.18 4.43,327.34 6.26,328.15 8.21,328.57 9.29,328.63 11.09,328.63">
        <lane id="-13_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="14.04" width="4.00" shape="2.03,318.65 2.03,319.91 2.23,321.52 2.77,322.93 3.66,324.21 4.10,324.65 5.43,325.59 6.88,326.24 8.48,326.58 9.33,326.63 11.09,326.63" type="driving"/>
    </edge>
    <edge id="-14" from="8.14" to="7.14" priority="1" type="driving" shape="394.41,10.07 394.41,8.90 394.18,6.92 393.49,5.05 392.38,3.39 391.53,2.53 389.91,1.37 388.09,0.54 386.14,0.09 384.81,0.00 384.14,0.00">
        <lane id="-14_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="13.03" width="4.00" shape="392.41,10.07 392.41,9.02 392.22,7.39 391.70,5.96 390.82,4.66 390.23,4.06 388.90,3.11 387.44,2.44 385.85,2.07 384.72,2.00 384.32,2.00" type="driving"/>
    </edge>
    <edge id="-15" from="15.13" to="20.15" priority="1" type="driving" shape="0.03,318.65 0.00,240.54 0.08,87.76 0.07,11.01">
        <lane id="-15_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="307.49" width="4.00" shape="-1.97,318.65 -2.00,240.54 -1.92,87.76 -1.93,11.16" type="driving"/>
    </edge>
    <edge id="-16" from="26" to="222" priority="1" type="driving" shape="336.95,317.82 336.93,282.19">
        <lane id="-16_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="35.63" width="4.00" shape="334.95,317.82 334.93,282.19" type="driving"/>
    </edge>
    <edge id="-17" from="222" to="278" priority="1" type="driving" shape="336.92,259.58 336.89,208.03">
        <lane id="-17_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="51.55" width="4.00" shape="334.92,259.58 334.89,208.03" type="driving"/>
    </edge>
    <edge id="-18" from="278" to="194" priority="1" type="driving" shape="336.87,184.94 336.85,142.96">
        <lane id="-18_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="41.98" width="4.00" shape="334.87,184.94 334.85,142.96" type="driving"/>
    </edge>
    <edge id="-19" from="194" to="143" priority="1" type="driving" shape="336.83,119.45 336.77,11.16">
        <lane id="-19_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="108.29" width="4.00" shape="334.83,119.45 334.77,11.16" type="driving"/>
    </edge>
    <edge id="-2" from="54" to="110" priority="1" type="driving" shape="145.02,328.66 102.75,328.66">
        <lane id="-2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="42.27" width="4.00" shape="145.02,330.66 102.75,330.66" type="driving"/>
    </edge>
    <edge id="-20" from="5.20" to="20.15" priority="1" type="driving" shape="10.07,0.07 9.42,0.07 7.44,0.30 5.56,0.98 3.88,2.06 2.68,3.27 1.55,4.92 0.73,6.74 0.23,8.68 0.07,10.60 0.07,11.01">
        <lane id="-20_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="13.13" width="4.00" shape="9.88,2.07 9.54,2.07 7.90,2.26 6.45,2.78 5.15,3.62 4.23,4.55 3.30,5.90 2.62,7.41 2.21,9.02 2.07,10.79" type="driving"/>
    </edge>
    <edge id="-21" from="110" to="171" priority="1" type="driving" shape="90.43,317.37 90.44,282.46">
        <lane id="-21_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="34.91" width="4.00" shape="88.43,317.37 88.44,282.46" type="driving"/>
    </edge>
    <edge id="-22" from="171" to="306" priority="1" type="driving" shape="90.44,260.46 90.45,208.77">
        <lane id="-22_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="51.69" width="4.00" shape="88.44,260.46 88.45,208.77" type="driving"/>
    </edge>
    <edge id="-23" from="306" to="255" priority="1" type="driving" shape="90.45,186.77 90.46,142.28">
        <lane id="-23_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="44.49" width="4.00" shape="88.45,186.77 88.46,142.28" type="driving"/>
    </edge>
    <edge id="-24" from="255" to="87" priority="1" type="driving" shape="90.46,120.28 90.48,11.31">
        <lane id="-24_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="108.97" width="4.00" shape="88.46,120.28 88.48,11.31" type="driving"/>
    </edge>
    <edge id="-25" from="54" to="332" priority="1" type="driving" shape="156.13,317.59 156.08,282.41">
        <lane id="-25_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="35.18" width="4.00" shape="154.13,317.59 154.08,282.41" type="driving"/>
    </edge>
    <edge id="-3" from="110" to="3.13" priority="1" type="driving" shape="79.44,328.65 11.09,328.63">
        <lane id="-3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="68.35" width="4.00" shape="79.44,330.65 11.09,330.63" type="driving"/>
    </edge>
    <edge id="-4" from="306" to="278" priority="1" type="driving" shape="101.48,197.20 325.70,197.09">
        <lane id="-4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="224.22" width="4.00" shape="101.48,195.20 325.70,195.09" type="driving"/>
    </edge>
    <edge id="-5" from="5.20" to="87" priority="1" type="driving" shape="10.07,0.07 79.70,0.03">
        <lane id="-5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="69.48" width="4.00" shape="10.22,-1.93 79.70,-1.97" type="driving"/>
    </edge>
    <edge id="-6" from="87" to="143" priority="1" type="driving" shape="101.68,0.02 290.59,0.00 325.78,0.00">
        <lane id="-6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="224.10" width="4.00" shape="101.68,-1.98 290.59,-2.00 325.78,-2.00" type="driving"/>
    </edge>
    <edge id="-7" from="143" to="7.14" priority="1" type="driving" shape="347.79,0.00 384.14,0.00">
        <lane id="-7_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="36.19" width="4.00" shape="347.79,-2.00 383.98,-2.00" type="driving"/>
    </edge>
    <edge id="-8" from="8.14" to="8.11" priority="1" type="driving" shape="394.41,10.07 394.38,87.29 394.35,241.25 394.44,318.76">
        <lane id="-8_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="308.53" width="4.00" shape="396.41,10.07 396.38,87.29 396.35,241.25 396.44,318.61" type="driving"/>
    </edge>
    <edge id="-9" from="171" to="332" priority="1" type="driving" shape="101.45,271.11 145.05,271.12">
        <lane id="-9_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="43.60" width="4.00" shape="101.45,269.11 145.05,269.12" type="driving"/>
    </edge>
    <edge id="0" from="26" to="11.0" priority="1" type="driving" shape="348.29,328.61 384.65,328.59">
        <lane id="0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="36.21" width="4.00" shape="348.29,326.61 384.50,326.59" type="driving"/>
    </edge>
    <edge id="1" from="54" to="26" priority="1" type="driving" shape="168.14,328.65 290.64,328.64 325.69,328.62">
        <lane id="1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="157.55" width="4.00" shape="168.14,326.65 290.64,326.64 325.69,326.62" type="driving"/>
    </edge>
    <edge id="10" from="222" to="332" priority="1" type="driving" shape="325.22,271.14 167.23,271.12">
        <lane id="10_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="157.99" width="4.00" shape="325.22,273.14 167.23,273.12" type="driving"/>
    </edge>
    <edge id="11" from="8.11" to="11.0" priority="1" type="driving" shape="394.44,318.76 394.44,319.64 394.39,320.61 393.96,322.56 393.12,324.37 391.90,325.95 391.21,326.59 389.54,327.68 387.66,328.36 385.68,328.59 384.65,328.59">
        <lane id="11_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="18.64" width="4.00" shape="396.44,318.91 396.44,319.69 396.38,320.88 395.87,323.20 394.84,325.42 393.38,327.30 392.45,328.17 390.44,329.48 388.12,330.32 385.80,330.59 384.80,330.59" type="driving"/>
    </edge>
    <edge id="12" from="194" to="255" priority="1" type="driving" shape="325.73,131.45 101.48,131.47">
        <lane id="12_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="224.25" width="4.00" shape="325.73,133.45 101.48,133.47" type="driving"/>
    </edge>
    <edge id="13" from="3.13" to="15.13" priority="1" type="driving" shape="11.09,328.63 9.29,328.63 8.21,328.57 6.26,328.15 4.43,327.34 2.81,326.18 2.13,325.51 0.99,323.88 0.27,322.01 0.03,320.03 0.03,318.65">
        <lane id="13_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="20.34" width="4.00" shape="11.09,330.63 9.25,330.63 7.94,330.56 5.64,330.06 3.43,329.09 1.52,327.71 0.60,326.81 -0.79,324.83 -1.69,322.50 -1.97,320.15 -1.97,318.65" type="driving"/>
    </edge>
    <edge id="14" from="7.14" to="8.14" priority="1" type="driving" shape="384.14,0.00 384.81,0.00 386.14,0.09 388.09,0.54 389.91,1.37 391.53,2.53 392.38,3.39 393.49,5.05 394.18,6.92 394.41,8.90 394.41,10.07">
        <lane id="14_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="19.34" width="4.00" shape="384.32,-2.00 384.90,-2.00 386.43,-1.89 388.74,-1.36 390.92,-0.37 392.83,1.00 393.94,2.12 395.28,4.14 396.14,6.45 396.41,8.78 396.41,10.07" type="driving"/>
    </edge>
    <edge id="15" from="20.15" to="15.13" priority="1" type="driving" shape="0.07,11.01 0.08,87.76 0.00,240.54 0.03,318.65">
        <lane id="15_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="307.49" width="4.00" shape="2.07,11.16 2.08,87.76 2.00,240.54 2.03,318.65" type="driving"/>
    </edge>
    <edge id="16" from="222" to="26" priority="1" type="driving" shape="336.93,282.19 336.95,317.82">
        <lane id="16_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="35.63" width="4.00" shape="338.93,282.19 338.95,317.82" type="driving"/>
    </edge>
    <edge id="17" from="278" to="222" priority="1" type="driving" shape="336.89,208.03 336.92,259.58">
        <lane id="17_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="51.55" width="4.00" shape="338.89,208.03 338.92,259.58" type="driving"/>
    </edge>
    <edge id="18" from="194" to="278" priority="1" type="driving" shape="336.85,142.96 336.87,184.94">
        <lane id="18_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="41.98" width="4.00" shape="338.85,142.96 338.87,184.94" type="driving"/>
    </edge>
    <edge id="19" from="143" to="194" priority="1" type="driving" shape="336.77,11.16 336.83,119.45">
        <lane id="19_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="108.29" width="4.00" shape="338.77,11.16 338.83,119.45" type="driving"/>
    </edge>
    <edge id="2" from="110" to="54" priority="1" type="driving" shape="102.75,328.66 145.02,328.66">
        <lane id="2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="42.27" width="4.00" shape="102.75,326.66 145.02,326.66" type="driving"/>
    </edge>
    <edge id="20" from="20.15" to="5.20" priority="1" type="driving" shape="0.07,11.01 0.07,10.60 0.23,8.68 0.73,6.74 1.55,4.92 2.68,3.27 3.88,2.06 5.56,0.98 7.44,0.30 9.42,0.07 10.07,0.07">
        <lane id="20_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="19.43" width="4.00" shape="-1.93,10.79 -1.93,10.52 -1.75,8.34 -1.16,6.07 -0.20,3.94 1.13,1.99 2.61,0.50 4.67,-0.82 6.98,-1.66 9.25,-1.92 9.88,-1.93" type="driving"/>
    </edge>
    <edge id="21" from="171" to="110" priority="1" type="driving" shape="90.44,282.46 90.43,317.37">
        <lane id="21_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="34.91" width="4.00" shape="92.44,282.46 92.43,317.37" type="driving"/>
    </edge>
    <edge id="22" from="306" to="171" priority="1" type="driving" shape="90.45,208.77 90.44,260.46">
        <lane id="22_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="51.69" width="4.00" shape="92.45,208.77 92.44,260.46" type="driving"/>
    </edge>
    <edge id="23" from="255" to="306" priority="1" type="driving" shape="90.46,142.28 90.45,186.77">
        <lane id="23_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="44.49" width="4.00" shape="92.46,142.28 92.45,186.77" type="driving"/>
    </edge>
    <edge id="24" from="87" to="255" priority="1" type="driving" shape="90.48,11.31 90.46,120.28">
        <lane id="24_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="108.97" width="4.00" shape="92.48,11.31 92.46,120.28" type="driving"/>
    </edge>
    <edge id="25" from="332" to="54" priority="1" type="driving" shape="156.08,282.41 156.13,317.59">
        <lane id="25_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="35.18" width="4.00" shape="158.08,282.41 158.13,317.59" type="driving"/>
    </edge>
    <edge id="3" from="3.13" to="110" priority="1" type="driving" shape="11.09,328.63 79.44,328.65">
        <lane id="3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="68.35" width="4.00" shape="11.09,326.63 79.44,326.65" type="driving"/>
    </edge>
    <edge id="4" from="278" to="306" priority="1" type="driving" shape="325.70,197.09 101.48,197.20">
        <lane id="4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="224.22" width="4.00" shape="325.70,199.09 101.48,199.20" type="driving"/>
    </edge>
    <edge id="5" from="87" to="5.20" priority="1" type="driving" shape="79.70,0.03 10.07,0.07">
        <lane id="5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="69.48" width="4.00" shape="79.70,2.03 10.22,2.07" type="driving"/>
    </edge>
    <edge id="6" from="143" to="87" priority="1" type="driving" shape="325.78,0.00 290.59,0.00 101.68,0.02">
        <lane id="6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="224.10" width="4.00" shape="325.78,2.00 290.59,2.00 101.68,2.02" type="driving"/>
    </edge>
    <edge id="7" from="7.14" to="143" priority="1" type="driving" shape="384.14,0.00 347.79,0.00">
        <lane id="7_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="36.19" width="4.00" shape="383.98,2.00 347.79,2.00" type="driving"/>
    </edge>
    <edge id="8" from="8.11" to="8.14" priority="1" type="driving" shape="394.44,318.76 394.35,241.25 394.38,87.29 394.41,10.07">
        <lane id="8_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="308.54" width="4.00" shape="392.44,318.61 392.35,241.25 392.38,87.29 392.41,10.07" type="driving"/>
    </edge>
    <edge id="9" from="332" to="171" priority="1" type="driving" shape="145.05,271.12 101.45,271.11">
        <lane id="9_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="43.60" width="4.00" shape="145.05,273.12 101.45,273.11" type="driving"/>
    </edge>

    <junction id="11.0" type="priority" x="384.65" y="328.59" incLanes="11_0 0_0" intLanes=":11.0_0_0 :11.0_1_0" shape="384.80,332.59 384.80,324.59 384.50,324.59 384.50,332.59">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="110" type="priority" x="91.10" y="323.01" incLanes="-2_0 21_0 3_0" intLanes=":110_0_0 :110_6_0 :110_2_0 :110_3_0 :110_4_0 :110_5_0" shape="102.75,332.66 102.75,324.66 100.21,324.46 98.13,323.85 96.51,322.84 95.35,321.42 94.66,319.60 94.43,317.37 86.43,317.37 86.24,319.59 85.65,321.41 84.68,322.83 83.32,323.84 81.58,324.45 79.44,324.65 79.44,332.65">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="143" type="priority" x="336.78" y="5.58" incLanes="-19_0 7_0 -6_0" intLanes=":143_0_0 :143_1_0 :143_2_0 :143_3_0 :143_4_0 :143_6_0" shape="332.77,11.16 340.77,11.16 340.96,8.97 341.55,7.18 342.52,5.79 343.89,4.80 345.64,4.20 347.79,4.00 347.79,-4.00 325.78,-4.00 325.78,4.00 327.91,4.20 329.66,4.80 331.02,5.79 331.99,7.18 332.57,8.97">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="15.13" type="priority" x="0.03" y="318.65" incLanes="13_0 15_0" intLanes=":15.13_0_0 :15.13_1_0" shape="-3.97,318.65 4.03,318.65 -3.97,318.65">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="171" type="priority" x="95.94" y="271.46" incLanes="9_0 22_0 -21_0" intLanes=":171_0_0 :171_1_0 :171_2_0 :171_3_0 :171_4_0 :171_6_0" shape="101.45,275.11 101.45,267.11 99.31,266.92 97.56,266.37 96.19,265.45 95.22,264.15 94.63,262.49 94.44,260.46 86.44,260.46 86.44,282.46 94.44,282.46 94.64,280.21 95.22,278.38 96.19,276.95 97.56,275.93 99.31,275.31">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="194" type="priority" x="331.29" y="131.21" incLanes="-18_0 19_0 -12_0" intLanes=":194_0_0 :194_1_0 :194_2_0 :194_6_0 :194_4_0 :194_5_0" shape="332.85,142.96 340.85,142.96 340.83,119.45 332.83,119.45 332.63,121.90 332.04,123.90 331.06,125.45 329.68,126.56 327.90,127.23 325.73,127.45 325.73,135.45 327.90,135.66 329.68,136.28 331.07,137.33 332.06,138.79 332.65,140.67">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="000000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="1"/>
        <request index="4" response="000010" foes="000010" cont="0"/>
        <request index="5" response="001110" foes="001110" cont="0"/>
    </junction>
    <junction id="20.15" type="priority" x="0.07" y="11.01" incLanes="-15_0 -20_0" intLanes=":20.15_0_0 :20.15_1_0" shape="-3.93,11.16 4.07,11.16 4.07,10.79 -3.93,10.79">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="222" type="priority" x="331.08" y="270.89" incLanes="-16_0 17_0 -10_0" intLanes=":222_0_0 :222_1_0 :222_2_0 :222_6_0 :222_4_0 :222_5_0" shape="332.93,282.19 340.93,282.19 340.92,259.58 332.92,259.58 332.71,261.89 332.07,263.78 331.00,265.25 329.50,266.30 327.57,266.93 325.22,267.14 325.22,275.14 327.57,275.34 329.50,275.92 331.00,276.90 332.07,278.27 332.71,280.04">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="000000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="1"/>
        <request index="4" response="000010" foes="000010" cont="0"/>
        <request index="5" response="001110" foes="001110" cont="0"/>
    </junction>
    <junction id="255" type="priority" x="95.97" y="131.28" incLanes="12_0 24_0 -23_0" intLanes=":255_0_0 :255_1_0 :255_2_0 :255_3_0 :255_4_0 :255_6_0" shape="101.48,135.47 101.48,127.47 99.33,127.27 97.58,126.67 96.21,125.67 95.24,124.28 94.65,122.48 94.46,120.28 86.46,120.28 86.46,142.28 94.46,142.28 94.66,140.20 95.24,138.50 96.22,137.17 97.58,136.23 99.34,135.66">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="26" type="priority" x="336.99" y="323.22" incLanes="-0_0 16_0 1_0" intLanes=":26_0_0 :26_6_0 :26_2_0 :26_3_0 :26_4_0 :26_5_0" shape="348.29,332.61 348.29,324.61 346.05,324.42 344.21,323.86 342.79,322.91 341.77,321.59 341.15,319.89 340.95,317.82 332.95,317.82 332.75,319.90 332.14,321.60 331.14,322.92 329.72,323.86 327.91,324.43 325.69,324.62 325.69,332.62">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="278" type="priority" x="331.29" y="196.49" incLanes="-17_0 18_0 -4_0" intLanes=":278_0_0 :278_1_0 :278_2_0 :278_6_0 :278_4_0 :278_5_0" shape="332.89,208.03 340.89,208.03 340.87,184.94 332.87,184.94 332.67,187.43 332.07,189.47 331.08,191.05 329.68,192.18 327.89,192.86 325.70,193.09 325.70,201.09 327.90,201.28 329.69,201.86 331.09,202.82 332.09,204.17 332.69,205.91">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="000000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="1"/>
        <request index="4" response="000010" foes="000010" cont="0"/>
        <request index="5" response="001110" foes="001110" cont="0"/>
    </junction>
    <junction id="3.13" type="priority" x="11.09" y="328.63" incLanes="-3_0 -13_0" intLanes=":3.13_0_0 :3.13_1_0" shape="11.09,332.63 11.09,324.63 11.08,332.63">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="306" type="priority" x="95.96" y="197.77" incLanes="4_0 23_0 -22_0" intLanes=":306_0_0 :306_1_0 :306_2_0 :306_3_0 :306_4_0 :306_6_0" shape="101.48,201.20 101.48,193.20 99.33,193.02 97.57,192.49 96.21,191.59 95.23,190.34 94.64,188.74 94.45,186.77 86.45,186.77 86.45,208.77 94.45,208.77 94.65,206.46 95.23,204.57 96.21,203.09 97.58,202.04 99.33,201.41">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="332" type="priority" x="156.14" y="276.77" incLanes="-25_0 10_0 -9_0" intLanes=":332_0_0 :332_1_0 :332_2_0 :332_3_0 :332_4_0 :332_6_0" shape="152.08,282.42 160.08,282.40 160.28,280.18 160.87,278.36 161.86,276.94 163.25,275.93 165.04,275.32 167.23,275.12 167.23,267.12 145.05,267.12 145.05,275.12 147.19,275.32 148.95,275.93 150.32,276.94 151.29,278.36 151.88,280.19">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="5.20" type="priority" x="10.07" y="0.07" incLanes="5_0 20_0" intLanes=":5.20_0_0 :5.20_1_0" shape="10.22,4.07 10.22,-3.93 9.88,-3.93 9.88,4.07">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="54" type="priority" x="156.58" y="323.12" incLanes="-1_0 25_0 2_0" intLanes=":54_0_0 :54_6_0 :54_2_0 :54_3_0 :54_4_0 :54_5_0" shape="168.14,332.65 168.14,324.65 165.70,324.45 163.69,323.87 162.14,322.88 161.02,321.51 160.36,319.74 160.13,317.58 152.13,317.60 151.94,319.75 151.34,321.52 150.36,322.89 148.97,323.88 147.20,324.46 145.02,324.66 145.02,332.66">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="7.14" type="priority" x="384.14" y="0.00" incLanes="-14_0 -7_0" intLanes=":7.14_0_0 :7.14_1_0" shape="384.32,4.00 384.35,-4.00 383.98,-4.00 383.98,4.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="8.11" type="priority" x="394.44" y="318.76" incLanes="-11_0 -8_0" intLanes=":8.11_0_0 :8.11_1_0" shape="390.44,318.91 398.44,318.93 398.44,318.60 390.44,318.61">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="8.14" type="priority" x="394.41" y="10.07" incLanes="14_0 8_0" intLanes=":8.14_0_0 :8.14_1_0" shape="398.41,10.07 390.41,10.07 398.41,10.07">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="87" type="priority" x="90.69" y="5.67" incLanes="6_0 -5_0 -24_0" intLanes=":87_0_0 :87_1_0 :87_2_0 :87_6_0 :87_4_0 :87_5_0" shape="101.68,4.02 101.68,-3.98 79.70,-3.97 79.70,4.03 81.77,4.23 83.47,4.84 84.79,5.85 85.73,7.26 86.29,9.08 86.48,11.31 94.48,11.31 94.68,9.08 95.28,7.26 96.28,5.84 97.68,4.83 99.48,4.22">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="000000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="1"/>
        <request index="4" response="000010" foes="000010" cont="0"/>
        <request index="5" response="001110" foes="001110" cont="0"/>
    </junction>

    <junction id=":110_6_0" type="internal" x="95.85" y="329.61" incLanes=":110_1_0 3_0" intLanes=":110_3_0 :110_4_0 :110_5_0"/>
    <junction id=":143_6_0" type="internal" x="332.04" y="-0.96" incLanes=":143_5_0 7_0" intLanes=":143_1_0 :143_2_0 :143_3_0"/>
    <junction id=":171_6_0" type="internal" x="89.49" y="275.99" incLanes=":171_5_0 22_0" intLanes=":171_1_0 :171_2_0 :171_3_0"/>
    <junction id=":194_6_0" type="internal" x="337.78" y="126.22" incLanes=":194_3_0 -18_0" intLanes=":194_0_0 :194_1_0 :194_5_0"/>
    <junction id=":222_6_0" type="internal" x="337.88" y="266.01" incLanes=":222_3_0 -16_0" intLanes=":222_0_0 :222_1_0 :222_5_0"/>
    <junction id=":255_6_0" type="internal" x="89.50" y="136.09" incLanes=":255_5_0 24_0" intLanes=":255_1_0 :255_2_0 :255_3_0"/>
    <junction id=":26_6_0" type="internal" x="341.78" y="329.56" incLanes=":26_1_0 1_0" intLanes=":26_3_0 :26_4_0 :26_5_0"/>
    <junction id=":278_6_0" type="internal" x="337.82" y="191.76" incLanes=":278_3_0 -17_0" intLanes=":278_0_0 :278_1_0 :278_5_0"/>
    <junction id=":306_6_0" type="internal" x="89.50" y="202.20" incLanes=":306_5_0 23_0" intLanes=":306_1_0 :306_2_0 :306_3_0"/>
    <junction id=":332_6_0" type="internal" x="151.29" y="270.16" incLanes=":332_5_0 10_0" intLanes=":332_1_0 :332_2_0 :332_3_0"/>
    <junction id=":54_6_0" type="internal" x="161.36" y="329.60" incLanes=":54_1_0 2_0" intLanes=":54_3_0 :54_4_0 :54_5_0"/>
    <junction id=":87_6_0" type="internal" x="85.83" y="-0.93" incLanes=":87_3_0 6_0" intLanes=":87_0_0 :87_1_0 :87_5_0"/>

    <connection from="-0" to="-1" fromLane="0" toLane="0" via=":26_0_0" dir="s" state="M">
        <param key="signalID" value="362"/>
    </connection>
    <connection from="-0" to="-16" fromLane="0" toLane="0" via=":26_1_0" dir="l" state="m">
        <param key="signalID" value="362"/>
    </connection>
    <connection from="-1" to="-2" fromLane="0" toLane="0" via=":54_0_0" dir="s" state="M">
        <param key="signalID" value="360 365"/>
    </connection>
    <connection from="-1" to="-25" fromLane="0" toLane="0" via=":54_1_0" dir="l" state="m">
        <param key="signalID" value="360 365"/>
    </connection>
    <connection from="-10" to="-17" fromLane="0" toLane="0" via=":222_4_0" dir="r" state="m">
        <param key="signalID" value="395 381"/>
    </connection>
    <connection from="-10" to="16" fromLane="0" toLane="0" via=":222_5_0" dir="l" state="m">
        <param key="signalID" value="395 381"/>
    </connection>
    <connection from="-11" to="8" fromLane="0" toLane="0" via=":8.11_0_0" dir="s" state="M"/>
    <connection from="-12" to="-19" fromLane="0" toLane="0" via=":194_4_0" dir="r" state="m">
        <param key="signalID" value="385 378"/>
    </connection>
    <connection from="-12" to="18" fromLane="0" toLane="0" via=":194_5_0" dir="l" state="m">
        <param key="signalID" value="385 378"/>
    </connection>
    <connection from="-13" to="3" fromLane="0" toLane="0" via=":3.13_1_0" dir="s" state="M"/>
    <connection from="-14" to="7" fromLane="0" toLane="0" via=":7.14_0_0" dir="s" state="M"/>
    <connection from="-15" to="20" fromLane="0" toLane="0" via=":20.15_0_0" dir="s" state="M"/>
    <connection from="-16" to="10" fromLane="0" toLane="0" via=":222_0_0" dir="r" state="M">
        <param key="signalID" value="361 383"/>
    </connection>
    <connection from="-16" to="-17" fromLane="0" toLane="0" via=":222_1_0" dir="s" state="M">
        <param key="signalID" value="361 383"/>
    </connection>
    <connection from="-17" to="4" fromLane="0" toLane="0" via=":278_0_0" dir="r" state="M">
        <param key="signalID" value="382 389"/>
    </connection>
    <connection from="-17" to="-18" fromLane="0" toLane="0" via=":278_1_0" dir="s" state="M">
        <param key="signalID" value="382 388 389"/>
    </connection>
    <connection from="-18" to="12" fromLane="0" toLane="0" via=":194_0_0" dir="r" state="M">
        <param key="signalID" value="379"/>
    </connection>
    <connection from="-18" to="-19" fromLane="0" toLane="0" via=":194_1_0" dir="s" state="M">
        <param key="signalID" value="380 379"/>
    </connection>
    <connection from="-19" to="6" fromLane="0" toLane="0" via=":143_0_0" dir="r" state="m">
        <param key="signalID" value="372"/>
    </connection>
    <connection from="-19" to="-7" fromLane="0" toLane="0" via=":143_1_0" dir="l" state="m">
        <param key="signalID" value="372"/>
    </connection>
    <connection from="-2" to="-3" fromLane="0" toLane="0" via=":110_0_0" dir="s" state="M">
        <param key="signalID" value="369 364"/>
    </connection>
    <connection from="-2" to="-21" fromLane="0" toLane="0" via=":110_1_0" dir="l" state="m">
        <param key="signalID" value="369 364"/>
    </connection>
    <connection from="-20" to="15" fromLane="0" toLane="0" via=":20.15_1_0" dir="s" state="M"/>
    <connection from="-21" to="-22" fromLane="0" toLane="0" via=":171_4_0" dir="s" state="M">
        <param key="signalID" value="376 370"/>
    </connection>
    <connection from="-21" to="-9" fromLane="0" toLane="0" via=":171_5_0" dir="l" state="m">
        <param key="signalID" value="376 370"/>
    </connection>
    <connection from="-22" to="-23" fromLane="0" toLane="0" via=":306_4_0" dir="s" state="M">
        <param key="signalID" value="375 391"/>
    </connection>
    <connection from="-22" to="-4" fromLane="0" toLane="0" via=":306_5_0" dir="l" state="m">
        <param key="signalID" value="375 391"/>
    </connection>
    <connection from="-23" to="-24" fromLane="0" toLane="0" via=":255_4_0" dir="s" state="M">
        <param key="signalID" value="390 386"/>
    </connection>
    <connection from="-23" to="-12" fromLane="0" toLane="0" via=":255_5_0" dir="l" state="m">
        <param key="signalID" value="390 386"/>
    </connection>
    <connection from="-24" to="5" fromLane="0" toLane="0" via=":87_4_0" dir="r" state="m">
        <param key="signalID" value="368 384"/>
    </connection>
    <connection from="-24" to="-6" fromLane="0" toLane="0" via=":87_5_0" dir="l" state="m">
        <param key="signalID" value="368 384"/>
    </connection>
    <connection from="-25" to="9" fromLane="0" toLane="0" via=":332_0_0" dir="r" state="m">
        <param key="signalID" value="363 394"/>
    </connection>
    <connection from="-25" to="-10" fromLane="0" toLane="0" via=":332_1_0" dir="l" state="m">
        <param key="signalID" value="363 394"/>
    </connection>
    <connection from="-3" to="13" fromLane="0" toLane="0" via=":3.13_0_0" dir="s" state="M">
        <param key="signalID" value="371"/>
    </connection>
    <connection from="-4" to="-18" fromLane="0" toLane="0" via=":278_4_0" dir="r" state="m">
        <param key="signalID" value="387 392"/>
    </connection>
    <connection from="-4" to="17" fromLane="0" toLane="0" via=":278_5_0" dir="l" state="m">
        <param key="signalID" value="387 392"/>
    </connection>
    <connection from="-5" to="-6" fromLane="0" toLane="0" via=":87_2_0" dir="s" state="M">
        <param key="signalID" value="366"/>
    </connection>
    <connection from="-5" to="24" fromLane="0" toLane="0" via=":87_3_0" dir="l" state="m">
        <param key="signalID" value="366"/>
    </connection>
    <connection from="-6" to="-7" fromLane="0" toLane="0" via=":143_4_0" dir="s" state="M">
        <param key="signalID" value="373 367"/>
    </connection>
    <connection from="-6" to="19" fromLane="0" toLane="0" via=":143_5_0" dir="l" state="m">
        <param key="signalID" value="373 367"/>
    </connection>
    <connection from="-7" to="14" fromLane="0" toLane="0" via=":7.14_1_0" dir="s" state="M">
        <param key="signalID" value="374"/>
    </connection>
    <connection from="-8" to="11" fromLane="0" toLane="0" via=":8.11_1_0" dir="s" state="M"/>
    <connection from="-9" to="-10" fromLane="0" toLane="0" via=":332_4_0" dir="s" state="M">
        <param key="signalID" value="393 377"/>
    </connection>
    <connection from="-9" to="25" fromLane="0" toLane="0" via=":332_5_0" dir="l" state="m">
        <param key="signalID" value="393 377"/>
    </connection>
    <connection from="0" to="-11" fromLane="0" toLane="0" via=":11.0_1_0" dir="s" state="M">
        <param key="signalID" value="362"/>
    </connection>
    <connection from="1" to="-16" fromLane="0" toLane="0" via=":26_4_0" dir="r" state="M">
        <param key="signalID" value="361"/>
    </connection>
    <connection from="1" to="0" fromLane="0" toLane="0" via=":26_5_0" dir="s" state="M">
        <param key="signalID" value="360"/>
    </connection>
    <connection from="10" to="25" fromLane="0" toLane="0" via=":332_2_0" dir="r" state="M">
        <param key="signalID" value="381 395"/>
    </connection>
    <connection from="10" to="9" fromLane="0" toLane="0" via=":332_3_0" dir="s" state="M">
        <param key="signalID" value="381 395"/>
    </connection>
    <connection from="11" to="-0" fromLane="0" toLane="0" via=":11.0_0_0" dir="s" state="M"/>
    <connection from="12" to="23" fromLane="0" toLane="0" via=":255_0_0" dir="r" state="m">
        <param key="signalID" value="378 385"/>
    </connection>
    <connection from="12" to="-24" fromLane="0" toLane="0" via=":255_1_0" dir="l" state="m">
        <param key="signalID" value="378 384"/>
    </connection>
    <connection from="13" to="-15" fromLane="0" toLane="0" via=":15.13_0_0" dir="s" state="M"/>
    <connection from="14" to="-8" fromLane="0" toLane="0" via=":8.14_0_0" dir="s" state="M"/>
    <connection from="15" to="-13" fromLane="0" toLane="0" via=":15.13_1_0" dir="s" state="M"/>
    <connection from="16" to="0" fromLane="0" toLane="0" via=":26_2_0" dir="r" state="m">
        <param key="signalID" value="383 361"/>
    </connection>
    <connection from="16" to="-1" fromLane="0" toLane="0" via=":26_3_0" dir="l" state="m">
        <param key="signalID" value="383 360"/>
    </connection>
    <connection from="17" to="16" fromLane="0" toLane="0" via=":222_2_0" dir="s" state="M">
        <param key="signalID" value="389 382"/>
    </connection>
    <connection from="17" to="10" fromLane="0" toLane="0" via=":222_3_0" dir="l" state="m">
        <param key="signalID" value="389 382"/>
    </connection>
    <connection from="18" to="17" fromLane="0" toLane="0" via=":278_2_0" dir="s" state="M">
        <param key="signalID" value="379 388"/>
    </connection>
    <connection from="18" to="4" fromLane="0" toLane="0" via=":278_3_0" dir="l" state="m">
        <param key="signalID" value="379 388"/>
    </connection>
    <connection from="19" to="18" fromLane="0" toLane="0" via=":194_2_0" dir="s" state="M">
        <param key="signalID" value="372 380"/>
    </connection>
    <connection from="19" to="12" fromLane="0" toLane="0" via=":194_3_0" dir="l" state="m">
        <param key="signalID" value="372 380"/>
    </connection>
    <connection from="2" to="-25" fromLane="0" toLane="0" via=":54_4_0" dir="r" state="M">
        <param key="signalID" value="363"/>
    </connection>
    <connection from="2" to="1" fromLane="0" toLane="0" via=":54_5_0" dir="s" state="M">
        <param key="signalID" value="365 364"/>
    </connection>
    <connection from="20" to="-5" fromLane="0" toLane="0" via=":5.20_1_0" dir="s" state="M"/>
    <connection from="21" to="2" fromLane="0" toLane="0" via=":110_2_0" dir="r" state="m">
        <param key="signalID" value="370 376"/>
    </connection>
    <connection from="21" to="-3" fromLane="0" toLane="0" via=":110_3_0" dir="l" state="m">
        <param key="signalID" value="371 376"/>
    </connection>
    <connection from="22" to="-9" fromLane="0" toLane="0" via=":171_2_0" dir="r" state="M">
        <param key="signalID" value="377 391"/>
    </connection>
    <connection from="22" to="21" fromLane="0" toLane="0" via=":171_3_0" dir="s" state="M">
        <param key="signalID" value="375 391"/>
    </connection>
    <connection from="23" to="-4" fromLane="0" toLane="0" via=":306_2_0" dir="r" state="M">
        <param key="signalID" value="386 392"/>
    </connection>
    <connection from="23" to="22" fromLane="0" toLane="0" via=":306_3_0" dir="s" state="M">
        <param key="signalID" value="386 390"/>
    </connection>
    <connection from="24" to="-12" fromLane="0" toLane="0" via=":255_2_0" dir="r" state="M">
        <param key="signalID" value="368 385"/>
    </connection>
    <connection from="24" to="23" fromLane="0" toLane="0" via=":255_3_0" dir="s" state="M">
        <param key="signalID" value="368 384"/>
    </connection>
    <connection from="25" to="1" fromLane="0" toLane="0" via=":54_2_0" dir="r" state="m">
        <param key="signalID" value="394 363"/>
    </connection>
    <connection from="25" to="-2" fromLane="0" toLane="0" via=":54_3_0" dir="l" state="m">
        <param key="signalID" value="394 364"/>
    </connection>
    <connection from="3" to="-21" fromLane="0" toLane="0" via=":110_4_0" dir="r" state="M">
        <param key="signalID" value="370"/>
    </connection>
    <connection from="3" to="2" fromLane="0" toLane="0" via=":110_5_0" dir="s" state="M">
        <param key="signalID" value="369 371"/>
    </connection>
    <connection from="4" to="22" fromLane="0" toLane="0" via=":306_0_0" dir="r" state="m">
        <param key="signalID" value="392 387"/>
    </connection>
    <connection from="4" to="-23" fromLane="0" toLane="0" via=":306_1_0" dir="l" state="m">
        <param key="signalID" value="390 387"/>
    </connection>
    <connection from="5" to="-20" fromLane="0" toLane="0" via=":5.20_0_0" dir="s" state="M">
        <param key="signalID" value="366"/>
    </connection>
    <connection from="6" to="24" fromLane="0" toLane="0" via=":87_0_0" dir="r" state="M">
        <param key="signalID" value="367 373"/>
    </connection>
    <connection from="6" to="5" fromLane="0" toLane="0" via=":87_1_0" dir="s" state="M">
        <param key="signalID" value="373 367"/>
    </connection>
    <connection from="7" to="19" fromLane="0" toLane="0" via=":143_2_0" dir="r" state="M">
        <param key="signalID" value="374"/>
    </connection>
    <connection from="7" to="6" fromLane="0" toLane="0" via=":143_3_0" dir="s" state="M">
        <param key="signalID" value="374"/>
    </connection>
    <connection from="8" to="-14" fromLane="0" toLane="0" via=":8.14_1_0" dir="s" state="M"/>
    <connection from="9" to="21" fromLane="0" toLane="0" via=":171_0_0" dir="r" state="m">
        <param key="signalID" value="377 393"/>
    </connection>
    <connection from="9" to="-22" fromLane="0" toLane="0" via=":171_1_0" dir="l" state="m">
        <param key="signalID" value="375 393"/>
    </connection>

    <connection from=":11.0_0" to="-0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":11.0_1" to="-11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":110_0" to="-3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":110_1" to="-21" fromLane="0" toLane="0" via=":110_6_0" dir="l" state="m"/>
    <connection from=":110_6" to="-21" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":110_2" to="2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":110_3" to="-3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":110_4" to="-21" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":110_5" to="2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":143_0" to="6" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":143_1" to="-7" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":143_2" to="19" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":143_3" to="6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":143_4" to="-7" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":143_5" to="19" fromLane="0" toLane="0" via=":143_6_0" dir="l" state="m"/>
    <connection from=":143_6" to="19" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":15.13_0" to="-15" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":15.13_1" to="-13" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":171_0" to="21" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":171_1" to="-22" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":171_2" to="-9" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":171_3" to="21" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":171_4" to="-22" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":171_5" to="-9" fromLane="0" toLane="0" via=":171_6_0" dir="l" state="m"/>
    <connection from=":171_6" to="-9" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":194_0" to="12" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":194_1" to="-19" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":194_2" to="18" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":194_3" to="12" fromLane="0" toLane="0" via=":194_6_0" dir="l" state="m"/>
    <connection from=":194_6" to="12" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":194_4" to="-19" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":194_5" to="18" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":20.15_0" to="20" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":20.15_1" to="15" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":222_0" to="10" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":222_1" to="-17" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":222_2" to="16" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":222_3" to="10" fromLane="0" toLane="0" via=":222_6_0" dir="l" state="m"/>
    <connection from=":222_6" to="10" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":222_4" to="-17" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":222_5" to="16" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":255_0" to="23" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":255_1" to="-24" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":255_2" to="-12" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":255_3" to="23" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":255_4" to="-24" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":255_5" to="-12" fromLane="0" toLane="0" via=":255_6_0" dir="l" state="m"/>
    <connection from=":255_6" to="-12" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":26_0" to="-1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":26_1" to="-16" fromLane="0" toLane="0" via=":26_6_0" dir="l" state="m"/>
    <connection from=":26_6" to="-16" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":26_2" to="0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":26_3" to="-1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":26_4" to="-16" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":26_5" to="0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":278_0" to="4" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":278_1" to="-18" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":278_2" to="17" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":278_3" to="4" fromLane="0" toLane="0" via=":278_6_0" dir="l" state="m"/>
    <connection from=":278_6" to="4" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":278_4" to="-18" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":278_5" to="17" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":3.13_0" to="13" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3.13_1" to="3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":306_0" to="22" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":306_1" to="-23" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":306_2" to="-4" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":306_3" to="22" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":306_4" to="-23" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":306_5" to="-4" fromLane="0" toLane="0" via=":306_6_0" dir="l" state="m"/>
    <connection from=":306_6" to="-4" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":332_0" to="9" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":332_1" to="-10" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":332_2" to="25" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":332_3" to="9" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":332_4" to="-10" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":332_5" to="25" fromLane="0" toLane="0" via=":332_6_0" dir="l" state="m"/>
    <connection from=":332_6" to="25" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":5.20_0" to="-20" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":5.20_1" to="-5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":54_0" to="-2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":54_1" to="-25" fromLane="0" toLane="0" via=":54_6_0" dir="l" state="m"/>
    <connection from=":54_6" to="-25" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":54_2" to="1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":54_3" to="-2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":54_4" to="-25" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":54_5" to="1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":7.14_0" to="7" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":7.14_1" to="14" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":8.11_0" to="8" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":8.11_1" to="11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":8.14_0" to="-8" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":8.14_1" to="-14" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_0" to="24" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_1" to="5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_2" to="-6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_3" to="24" fromLane="0" toLane="0" via=":87_6_0" dir="l" state="m"/>
    <connection from=":87_6" to="24" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":87_4" to="5" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_5" to="-6" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
