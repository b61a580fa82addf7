MODULE Mini_b
    ! robarch export: design Mini, robot gantry-irb4600
    ! joint targets: arm joints in deg; gantry gantry_x=eax_a, gantry_y=eax_b, gantry_z=eax_c in mm
    ! robot actions of beam b
    CONST jointtarget jA5_M0_1 := [[-158.2287,-55.7722,-136.3753,0.0000,102.1476,158.2287],[202.935,1717.732,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M0_2 := [[-38.0928,93.4829,-176.5967,-180.0000,6.8862,128.0928],[202.935,1717.732,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M0_3 := [[-38.0928,93.4829,-176.5967,-180.0000,6.8862,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_1 := [[-38.0928,92.1720,-175.3411,-180.0000,6.8309,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_2 := [[-38.0928,90.8628,-174.0615,-180.0000,6.8013,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_3 := [[-38.0928,89.5545,-172.7573,-180.0000,6.7972,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_4 := [[-38.0928,88.2466,-171.4279,-180.0000,6.8187,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_5 := [[-38.0928,86.9383,-170.0726,-180.0000,6.8656,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_6 := [[-38.0928,85.6287,-168.6906,-180.0000,6.9381,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_7 := [[-38.0928,84.3173,-167.2810,-180.0000,7.0363,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M2_8 := [[-38.0928,83.0030,-165.8427,-180.0000,7.1603,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_1 := [[-38.0928,84.3173,-167.2810,-180.0000,7.0363,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_2 := [[-38.0928,85.6287,-168.6906,-180.0000,6.9381,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_3 := [[-38.0928,86.9383,-170.0726,-180.0000,6.8656,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_4 := [[-38.0928,88.2466,-171.4279,-180.0000,6.8187,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_5 := [[-38.0928,89.5545,-172.7573,-180.0000,6.7972,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_6 := [[-38.0928,90.8628,-174.0615,-180.0000,6.8013,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_7 := [[-38.0928,92.1720,-175.3411,-180.0000,6.8309,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA5_M5_8 := [[-38.0928,93.4829,-176.5967,-180.0000,6.8862,128.0928],[5518.981,1230.983,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA6_M0_1 := [[123.7646,116.8733,-131.9724,-180.0000,74.9010,56.2354],[3296.261,4538.922,3265.299,9E9,9E9,9E9]];
    CONST jointtarget jA6_M0_2 := [[123.7646,116.8733,-131.9724,-180.0000,74.9010,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_1 := [[123.7646,116.1967,-131.9492,-180.0000,74.2475,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_2 := [[123.7646,115.5020,-131.8927,-180.0000,73.6094,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_3 := [[123.7646,114.7894,-131.8026,-180.0000,72.9868,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_4 := [[123.7646,114.0589,-131.6789,-180.0000,72.3800,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_5 := [[123.7646,113.3106,-131.5213,-180.0000,71.7893,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_6 := [[123.7646,112.5446,-131.3297,-180.0000,71.2149,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_7 := [[123.7646,111.7609,-131.1037,-180.0000,70.6572,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_8 := [[123.7646,110.9594,-130.8430,-180.0000,70.1165,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_9 := [[123.7646,110.1402,-130.5471,-180.0000,69.5931,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_10 := [[123.7646,109.3031,-130.2155,-180.0000,69.0876,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_11 := [[123.7646,108.4480,-129.8478,-180.0000,68.6002,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M1_12 := [[123.7646,107.5748,-129.4432,-180.0000,68.1316,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_1 := [[123.7646,108.4480,-129.8478,-180.0000,68.6002,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_2 := [[123.7646,109.3031,-130.2155,-180.0000,69.0876,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_3 := [[123.7646,110.1402,-130.5471,-180.0000,69.5931,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_4 := [[123.7646,110.9594,-130.8430,-180.0000,70.1165,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_5 := [[123.7646,111.7609,-131.1037,-180.0000,70.6572,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_6 := [[123.7646,112.5446,-131.3297,-180.0000,71.2149,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_7 := [[123.7646,113.3106,-131.5213,-180.0000,71.7893,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_8 := [[123.7646,114.0589,-131.6789,-180.0000,72.3800,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_9 := [[123.7646,114.7894,-131.8026,-180.0000,72.9868,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_10 := [[123.7646,115.5020,-131.8927,-180.0000,73.6094,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_11 := [[123.7646,116.1967,-131.9492,-180.0000,74.2475,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];
    CONST jointtarget jA6_M4_12 := [[123.7646,116.8733,-131.9724,-180.0000,74.9010,56.2354],[3296.261,4538.922,1904.817,9E9,9E9,9E9]];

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
        MoveAbsJ jA5_M0_1\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M0_2\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA5_M0_3\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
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
        MoveAbsJ jA6_M0_1\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA6_M0_2\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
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
