MODULE Mini_a
    ! robarch export: design Mini, robot gantry-irb4600
    ! joint targets: arm joints in deg; gantry gantry_x=eax_a, gantry_y=eax_b, gantry_z=eax_c in mm
    ! robot actions of beam a
    CONST jointtarget jA0_M0_1 := [[-138.4614,3.8289,-168.1045,0.0000,74.2756,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_1 := [[-138.4614,3.6363,-166.7932,0.0000,73.1569,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_2 := [[-138.4614,3.4179,-165.4534,0.0000,72.0355,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_3 := [[-138.4614,3.1734,-164.0841,0.0000,70.9107,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_4 := [[-138.4614,2.9025,-162.6842,0.0000,69.7817,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_5 := [[-138.4614,2.6049,-161.2527,0.0000,68.6478,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_6 := [[-138.4614,2.2801,-159.7882,0.0000,67.5081,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_7 := [[-138.4614,1.9275,-158.2891,0.0000,66.3616,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M1_8 := [[-138.4614,1.5464,-156.7538,0.0000,65.2073,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_1 := [[-138.4614,1.9275,-158.2891,0.0000,66.3616,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_2 := [[-138.4614,2.2801,-159.7882,0.0000,67.5081,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_3 := [[-138.4614,2.6049,-161.2527,0.0000,68.6478,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_4 := [[-138.4614,2.9025,-162.6842,0.0000,69.7817,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_5 := [[-138.4614,3.1734,-164.0841,0.0000,70.9107,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_6 := [[-138.4614,3.4179,-165.4534,0.0000,72.0355,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_7 := [[-138.4614,3.6363,-166.7932,0.0000,73.1569,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA0_M3_8 := [[-138.4614,3.8289,-168.1045,0.0000,74.2756,138.4614],[-464.810,-822.433,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA2_M0_1 := [[-26.5946,40.6870,-158.9902,-91.8127,43.1888,70.5296],[2766.119,1430.109,3274.008,9E9,9E9,9E9]];
    CONST jointtarget jA2_M0_2 := [[30.0293,59.3435,-154.3767,-138.2858,27.4535,36.1444],[4401.527,2570.284,3362.953,9E9,9E9,9E9]];
    CONST jointtarget jA2_M0_3 := [[57.6507,68.4443,-152.1263,-160.9556,19.7777,19.3711],[5199.287,3126.468,3406.340,9E9,9E9,9E9]];
    CONST jointtarget jA2_M0_4 := [[71.4614,72.9946,-151.0011,-172.2905,15.9399,10.9845],[5598.167,3404.559,3428.034,9E9,9E9,9E9]];
    CONST jointtarget jA2_M0_5 := [[70.6156,85.3326,-156.2554,-180.0000,19.0772,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_1 := [[70.6156,83.9938,-154.8082,-180.0000,19.1856,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_2 := [[70.6156,82.6448,-153.3224,-180.0000,19.3224,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_3 := [[70.6156,81.2844,-151.7963,-180.0000,19.4882,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_4 := [[70.6156,79.9112,-150.2273,-180.0000,19.6839,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_5 := [[70.6156,78.5236,-148.6131,-180.0000,19.9105,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_6 := [[70.6156,77.1199,-146.9506,-180.0000,20.1693,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_7 := [[70.6156,75.6980,-145.2365,-180.0000,20.4615,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_8 := [[70.6156,74.2558,-143.4668,-180.0000,20.7890,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_1 := [[70.6156,75.6980,-145.2365,-180.0000,20.4615,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_2 := [[70.6156,77.1199,-146.9506,-180.0000,20.1693,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_3 := [[70.6156,78.5236,-148.6131,-180.0000,19.9105,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_4 := [[70.6156,79.9112,-150.2273,-180.0000,19.6839,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_5 := [[70.6156,81.2844,-151.7963,-180.0000,19.4882,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_6 := [[70.6156,82.6448,-153.3224,-180.0000,19.3224,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_7 := [[70.6156,83.9938,-154.8082,-180.0000,19.1856,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_8 := [[70.6156,85.3326,-156.2554,-180.0000,19.0772,19.3844],[5996.810,3430.128,3396.549,9E9,9E9,9E9]];
    CONST jointtarget jA3_M0_1 := [[74.0185,83.1842,-146.1496,-190.9189,12.9011,21.7404],[5837.570,3284.950,3508.940,9E9,9E9,9E9]];
    CONST jointtarget jA3_M0_2 := [[101.2286,-51.3955,49.7385,-180.0000,88.3430,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_1 := [[101.2286,-51.0942,48.5065,-180.0000,87.4123,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_2 := [[101.2286,-50.7713,47.2639,-180.0000,86.4926,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_3 := [[101.2286,-50.4279,46.0105,-180.0000,85.5827,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_4 := [[101.2286,-50.0648,44.7465,-180.0000,84.6816,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_5 := [[101.2286,-49.6831,43.4716,-180.0000,83.7886,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_6 := [[101.2286,-49.2833,42.1859,-180.0000,82.9026,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_7 := [[101.2286,-48.8662,40.8892,-180.0000,82.0229,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_8 := [[101.2286,-48.4325,39.5812,-180.0000,81.1488,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_9 := [[101.2286,-47.9826,38.2619,-180.0000,80.2794,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_10 := [[101.2286,-47.5170,36.9311,-180.0000,79.4140,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_11 := [[101.2286,-47.0362,35.5883,-180.0000,78.5522,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_12 := [[101.2286,-46.5404,34.2335,-180.0000,77.6931,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_1 := [[101.2286,-47.0362,35.5883,-180.0000,78.5522,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_2 := [[101.2286,-47.5170,36.9311,-180.0000,79.4140,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_3 := [[101.2286,-47.9826,38.2619,-180.0000,80.2794,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_4 := [[101.2286,-48.4325,39.5812,-180.0000,81.1488,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_5 := [[101.2286,-48.8662,40.8892,-180.0000,82.0229,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_6 := [[101.2286,-49.2833,42.1859,-180.0000,82.9026,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_7 := [[101.2286,-49.6831,43.4716,-180.0000,83.7886,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_8 := [[101.2286,-50.0648,44.7465,-180.0000,84.6816,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_9 := [[101.2286,-50.4279,46.0105,-180.0000,85.5827,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_10 := [[101.2286,-50.7713,47.2639,-180.0000,86.4926,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_11 := [[101.2286,-51.0942,48.5065,-180.0000,87.4123,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_12 := [[101.2286,-51.3955,49.7385,-180.0000,88.3430,78.7714],[2113.660,1572.524,2794.865,9E9,9E9,9E9]];

    PROC A0_PickGripperFromStorage()
        ! Pick PG1500 ('g3') from storage
        ! plan step 1: (pick_gripper_from_storage g3)
        ! A0_M0 free: Free move before: Linear advance to storage frame of PG1500 ('g3')
        MoveAbsJ jA0_M0_1\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        ! A0_M1 linear: Linear advance to storage frame of PG1500 ('g3')
        MoveAbsJ jA0_M1_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M1_8\NoEOffs, v200, fine, tTC\WObj:=wobj0;
        ! A0_M2 digital_output: Tool changer lock PG1500 ('g3')
        SetDO doTCLock, 1;
        WaitDI diTCLocked, 1;
        ! A0_M3 linear: Linear retract from storage with PG1500 ('g3')
        MoveAbsJ jA0_M3_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA0_M3_8\NoEOffs, v200, fine, tTC\WObj:=wobj0;
    ENDPROC

    PROC A1_LoadBeam()
        ! Operator load Beam ('a') for pickup
        ! plan step 2: (assemble_beam_by_ground_connection a g3 pg1500)
        ! A1_M0 operator: Operator load Beam ('a') to pickup location
        TPWrite "A1_M0: Load beam a at the pickup station, face +z up; press PLAY when done";
        Stop;
    ENDPROC

    PROC A2_PickBeamWithGripper()
        ! Pick Beam ('a') from pickup station using Gripper ('g3')
        ! plan step 2: (assemble_beam_by_ground_connection a g3 pg1500)
        ! A2_M0 free: Free move to reach pickup approach frame of Beam ('a')
        MoveAbsJ jA2_M0_1\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M0_2\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M0_3\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M0_4\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M0_5\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        ! A2_M1 digital_output: Gripper ('g3') open gripper before gripping Beam ('a')
        SetDO doGripper, 0;
        WaitTime 1.00;
        ! A2_M2 linear: Linear advance to pickup frame of Beam ('a')
        MoveAbsJ jA2_M2_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M2_8\NoEOffs, v200, fine, tTC\WObj:=wobj0;
        ! A2_M3 digital_output: Gripper ('g3') close gripper to grip Beam ('a')
        SetDO doGripper, 1;
        WaitTime 1.00;
        ! A2_M4 set_payload: Set workpiece weight to 9.20 kg for Beam ('a')
        GripLoad ld_a;
        ! A2_M5 linear: Linear retract after picking up Beam ('a')
        MoveAbsJ jA2_M5_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M5_8\NoEOffs, v200, fine, tTC\WObj:=wobj0;
    ENDPROC

    PROC A3_BeamPlacementWithoutClamps()
        ! Place Beam ('a') to final location without clamps
        ! plan step 2: (assemble_beam_by_ground_connection a g3 pg1500)
        ! A3_M0 free: Free move before: Linear advance to final frame of Beam ('a')
        MoveAbsJ jA3_M0_1\NoEOffs, v1000, z50, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M0_2\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        ! A3_M1 linear: Linear advance to final frame of Beam ('a')
        MoveAbsJ jA3_M1_1\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_2\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_3\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_4\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_5\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_6\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_7\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_8\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_9\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_10\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_11\NoEOffs, v50, z1, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M1_12\NoEOffs, v50, fine, tTC\WObj:=wobj0;
        ! A3_M2 digital_output: Open Gripper ('g3') and let go of Beam ('a')
        SetDO doGripper, 0;
        WaitTime 1.00;
        ! A3_M3 set_payload: Set workpiece weight to zero
        GripLoad load0;
        ! A3_M4 linear: Linear retract after placing Beam ('a')
        MoveAbsJ jA3_M4_1\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_2\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_3\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_4\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_5\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_6\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_7\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_8\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_9\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_10\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_11\NoEOffs, v200, z5, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_12\NoEOffs, v200, fine, tTC\WObj:=wobj0;
    ENDPROC

ENDMODULE
