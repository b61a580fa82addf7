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
    CONST jointtarget jA2_M0_1 := [[27.9676,109.9031,-154.4757,-180.0000,45.4275,62.0324],[4745.517,2931.605,3098.287,9E9,9E9,9E9]];
    CONST jointtarget jA2_M0_2 := [[27.9676,109.9031,-154.4757,-180.0000,45.4275,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_1 := [[27.9676,108.8101,-153.7721,-180.0000,45.0380,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_2 := [[27.9676,107.7069,-153.0386,-180.0000,44.6683,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_3 := [[27.9676,106.5935,-152.2747,-180.0000,44.3188,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_4 := [[27.9676,105.4697,-151.4798,-180.0000,43.9899,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_5 := [[27.9676,104.3353,-150.6534,-180.0000,43.6819,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_6 := [[27.9676,103.1900,-149.7946,-180.0000,43.3954,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_7 := [[27.9676,102.0335,-148.9028,-180.0000,43.1307,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M2_8 := [[27.9676,100.8655,-147.9770,-180.0000,42.8885,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_1 := [[27.9676,102.0335,-148.9028,-180.0000,43.1307,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_2 := [[27.9676,103.1900,-149.7946,-180.0000,43.3954,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_3 := [[27.9676,104.3353,-150.6534,-180.0000,43.6819,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_4 := [[27.9676,105.4697,-151.4798,-180.0000,43.9899,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_5 := [[27.9676,106.5935,-152.2747,-180.0000,44.3188,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_6 := [[27.9676,107.7069,-153.0386,-180.0000,44.6683,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_7 := [[27.9676,108.8101,-153.7721,-180.0000,45.0380,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA2_M5_8 := [[27.9676,109.9031,-154.4757,-180.0000,45.4275,62.0324],[4745.517,2931.605,2693.192,9E9,9E9,9E9]];
    CONST jointtarget jA3_M0_1 := [[27.9676,109.9031,-154.4757,-180.0000,45.4275,62.0324],[4745.517,2931.605,3693.192,9E9,9E9,9E9]];
    CONST jointtarget jA3_M0_2 := [[-158.2287,-55.7722,-136.3753,0.0000,102.1476,158.2287],[202.935,1717.732,3693.192,9E9,9E9,9E9]];
    CONST jointtarget jA3_M0_3 := [[-158.2287,-55.7722,-136.3753,0.0000,102.1476,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_1 := [[-158.2287,-55.2305,-136.1359,0.0000,101.3663,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_2 := [[-158.2287,-54.7080,-135.8641,0.0000,100.5720,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_3 := [[-158.2287,-54.2051,-135.5595,0.0000,99.7646,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_4 := [[-158.2287,-53.7222,-135.2219,0.0000,98.9441,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_5 := [[-158.2287,-53.2598,-134.8507,0.0000,98.1105,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_6 := [[-158.2287,-52.8182,-134.4454,0.0000,97.2636,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_7 := [[-158.2287,-52.3979,-134.0054,0.0000,96.4034,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_8 := [[-158.2287,-51.9995,-133.5302,0.0000,95.5297,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_9 := [[-158.2287,-51.6235,-133.0188,0.0000,94.6423,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_10 := [[-158.2287,-51.2704,-132.4706,0.0000,93.7410,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_11 := [[-158.2287,-50.9409,-131.8846,0.0000,92.8255,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M1_12 := [[-158.2287,-50.6357,-131.2598,0.0000,91.8955,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_1 := [[-158.2287,-50.9409,-131.8846,0.0000,92.8255,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_2 := [[-158.2287,-51.2704,-132.4706,0.0000,93.7410,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_3 := [[-158.2287,-51.6235,-133.0188,0.0000,94.6423,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_4 := [[-158.2287,-51.9995,-133.5302,0.0000,95.5297,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_5 := [[-158.2287,-52.3979,-134.0054,0.0000,96.4034,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_6 := [[-158.2287,-52.8182,-134.4454,0.0000,97.2636,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_7 := [[-158.2287,-53.2598,-134.8507,0.0000,98.1105,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_8 := [[-158.2287,-53.7222,-135.2219,0.0000,98.9441,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_9 := [[-158.2287,-54.2051,-135.5595,0.0000,99.7646,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_10 := [[-158.2287,-54.7080,-135.8641,0.0000,100.5720,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_11 := [[-158.2287,-55.2305,-136.1359,0.0000,101.3663,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];
    CONST jointtarget jA3_M4_12 := [[-158.2287,-55.7722,-136.3753,0.0000,102.1476,158.2287],[202.935,1717.732,2077.592,9E9,9E9,9E9]];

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
        MoveAbsJ jA2_M0_1\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA2_M0_2\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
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
        MoveAbsJ jA3_M0_1\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M0_2\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M0_3\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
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
        MoveAbsJ jA3_M4_11\NoEOffs, v200, fine, tTC\WObj:=wobj0;
        MoveAbsJ jA3_M4_12\NoEOffs, v200, fine, tTC\WObj:=wobj0;
    ENDPROC

ENDMODULE
