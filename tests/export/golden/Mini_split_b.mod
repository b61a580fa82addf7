MODULE Mini_b
    ! robarch export: design Mini, robot gantry-irb4600
    ! joint targets: arm joints in deg; gantry gantry_x=eax_a, gantry_y=eax_b, gantry_z=eax_c in mm
    ! robot actions of beam b
    CONST jointtarget jA5_M0_1 := [[33.9149,3.5721,-16.0948,-156.1998,64.7150,-23.1203],[4944.750,1528.312,2983.419,9E9,9E9,9E9]];
    CONST jointtarget jA5_M0_2 := [[-48.1104,54.1104,-90.1215,-165.2446,45.8902,-84.8888],[6384.026,1158.693,3009.898,9E9,9E9,9E9]];
    CONST jointtarget jA5_M0_3 := [[-89.1230,79.3795,-127.1348,-169.7669,36.4779,-115.7731],[7103.665,973.883,3023.138,9E9,9E9,9E9]];
    CONST jointtarget jA5_M0_4 := [[-130.8053,102.6349,-165.0010,-180.0000,27.6338,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_1 := [[-130.8053,101.3920,-163.9928,-180.0000,27.3992,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_2 := [[-130.8053,100.1442,-162.9562,-180.0000,27.1880,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_3 := [[-130.8053,98.8911,-161.8906,-180.0000,27.0006,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_4 := [[-130.8053,97.6324,-160.7953,-180.0000,26.8371,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_5 := [[-130.8053,96.3677,-159.6698,-180.0000,26.6979,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_6 := [[-130.8053,95.0964,-158.5130,-180.0000,26.5834,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_7 := [[-130.8053,93.8180,-157.3242,-180.0000,26.4938,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_8 := [[-130.8053,92.5319,-156.1023,-180.0000,26.4296,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_1 := [[-130.8053,93.8180,-157.3242,-180.0000,26.4938,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_2 := [[-130.8053,95.0964,-158.5130,-180.0000,26.5834,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_3 := [[-130.8053,96.3677,-159.6698,-180.0000,26.6979,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_4 := [[-130.8053,97.6324,-160.7953,-180.0000,26.8371,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_5 := [[-130.8053,98.8911,-161.8906,-180.0000,27.0006,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_6 := [[-130.8053,100.1442,-162.9562,-180.0000,27.1880,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_7 := [[-130.8053,101.3920,-163.9928,-180.0000,27.3992,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_8 := [[-130.8053,102.6349,-165.0010,-180.0000,27.6338,-139.1947],[7596.227,730.245,3016.782,9E9,9E9,9E9]];
    CONST jointtarget jA6_M0_1 := [[-124.8787,80.6491,-144.1156,-181.3475,7.6744,-108.1229],[6875.611,1012.063,3164.950,9E9,9E9,9E9]];
    CONST jointtarget jA6_M0_2 := [[-82.8725,6.2255,-45.4298,-171.2885,-33.4771,-39.5439],[5867.635,1869.209,3473.363,9E9,9E9,9E9]];
    CONST jointtarget jA6_M0_3 := [[-59.7318,-12.2078,-18.6865,-170.0193,-28.4535,-15.3936],[5352.608,2137.279,3454.535,9E9,9E9,9E9]];
    CONST jointtarget jA6_M0_4 := [[81.1471,-52.4340,51.5610,-180.0000,89.1270,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_1 := [[81.1471,-52.1479,50.3389,-180.0000,88.1910,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_2 := [[81.1471,-51.8393,49.1063,-180.0000,87.2670,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_3 := [[81.1471,-51.5094,47.8632,-180.0000,86.3539,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_4 := [[81.1471,-51.1591,46.6097,-180.0000,85.4506,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_5 := [[81.1471,-50.7894,45.3456,-180.0000,84.5562,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_6 := [[81.1471,-50.4013,44.0710,-180.0000,83.6697,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_7 := [[81.1471,-49.9954,42.7857,-180.0000,82.7902,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_8 := [[81.1471,-49.5725,41.4895,-180.0000,81.9170,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_9 := [[81.1471,-49.1331,40.1824,-180.0000,81.0493,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_10 := [[81.1471,-48.6779,38.8642,-180.0000,80.1863,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_11 := [[81.1471,-48.2072,37.5346,-180.0000,79.3274,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_12 := [[81.1471,-47.7215,36.1933,-180.0000,78.4718,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_1 := [[81.1471,-48.2072,37.5346,-180.0000,79.3274,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_2 := [[81.1471,-48.6779,38.8642,-180.0000,80.1863,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_3 := [[81.1471,-49.1331,40.1824,-180.0000,81.0493,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_4 := [[81.1471,-49.5725,41.4895,-180.0000,81.9170,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_5 := [[81.1471,-49.9954,42.7857,-180.0000,82.7902,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_6 := [[81.1471,-50.4013,44.0710,-180.0000,83.6697,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_7 := [[81.1471,-50.7894,45.3456,-180.0000,84.5562,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_8 := [[81.1471,-51.1591,46.6097,-180.0000,85.4506,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_9 := [[81.1471,-51.5094,47.8632,-180.0000,86.3539,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_10 := [[81.1471,-51.8393,49.1063,-180.0000,87.2670,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_11 := [[81.1471,-52.1479,50.3389,-180.0000,88.1910,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_12 := [[81.1471,-52.4340,51.5610,-180.0000,89.1270,98.8529],[1911.626,3167.392,2761.924,9E9,9E9,9E9]];

    PROC A4_LoadBeam()
        ! Operator load Beam ('b') for pickup
        ! plan step 3: (assemble_beam_by_ground_connection b g3 pg1500)
        ! A4_M0 operator: Operator load Beam ('b') to pickup location
        TPWrite "A4_M0: Load beam b at the pickup station, face +z up; press PLAY when done";
        Stop;
    ENDPROC

    PROC A5_PickBeamWithGripper()
        ! Pick Beam ('b') from pickup station using Gripper ('g3')
        ! plan step 3: (assemble_beam_by_ground_connection b g3 pg1500)
        ! A5_M0 free: Free move to reach pickup approach frame of Beam ('b')
        MoveAbsJ jA5_M0_1\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M0_2\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M0_3\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M0_4\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        ! A5_M1 digital_output: Gripper ('g3') open gripper before gripping Beam ('b')
        SetDO doGripper, 0;
        WaitTime 1.00;
        ! A5_M2 linear: Linear advance to pickup frame of Beam ('b')
        MoveAbsJ jA5_M2_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M2_8\NoEOffs, v200, fine, tTC\WObj:=wobj0;
        ! A5_M3 digital_output: Gripper ('g3') close gripper to grip Beam ('b')
        SetDO doGripper, 1;
        WaitTime 1.00;
        ! A5_M4 set_payload: Set workpiece weight to 9.20 kg for Beam ('b')
        GripLoad ld_b;
        ! A5_M5 linear: Linear retract after picking up Beam ('b')
        MoveAbsJ jA5_M5_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M5_8\NoEOffs, v200, fine, tTC\WObj:=wobj0;
    ENDPROC

    PROC A6_BeamPlacementWithoutClamps()
        ! Place Beam ('b') to final location without clamps
        ! plan step 3: (assemble_beam_by_ground_connection b g3 pg1500)
        ! A6_M0 free: Free move before: Linear advance to final frame of Beam ('b')
        MoveAbsJ jA6_M0_1\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M0_2\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M0_3\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M0_4\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        ! A6_M1 linear: Linear advance to final frame of Beam ('b')
        MoveAbsJ jA6_M1_1\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_2\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_3\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_4\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_5\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_6\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_7\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_8\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_9\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_10\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_11\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M1_12\NoEOffs, v50, fine, tTC\WObj:=wobj0;
        ! A6_M2 digital_output: Open Gripper ('g3') and let go of Beam ('b')
        SetDO doGripper, 0;
        WaitTime 1.00;
        ! A6_M3 set_payload: Set workpiece weight to zero
        GripLoad load0;
        ! A6_M4 linear: Linear retract after placing Beam ('b')
        MoveAbsJ jA6_M4_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_8\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_9\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_10\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_11\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M4_12\NoEOffs, v200, fine, tTC\WObj:=wobj0;
    ENDPROC

ENDMODULE
