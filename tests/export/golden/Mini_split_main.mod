MODULE Mini_main
    ! robarch export: design Mini, robot gantry-irb4600
    ! joint targets: arm joints in deg; gantry gantry_x=eax_a, gantry_y=eax_b, gantry_z=eax_c in mm
    ! signals used (configure in EIO): doTCLock, diTCLocked, doGripper, doCl_c1_Touch, diCl_c1_Done, doCl_c2_Touch, diCl_c2_Done, doCl_c1_Sync, doCl_c2_Sync, doCl_c1_Open, doCl_c2_Open
    PERS tooldata tTC := [TRUE,[[0.000,0.000,100.000],[1.000000,0.000000,0.000000,0.000000]],[5,[0,0,50],[1,0,0,0],0,0,0]];
    PERS loaddata ld_a := [9.200,[0,0,0],[1,0,0,0],0,0,0];
    PERS loaddata ld_b := [9.200,[0,0,0],[1,0,0,0],0,0,0];
    PERS loaddata ld_c := [9.200,[0,0,0],[1,0,0,0],0,0,0];
    CONST jointtarget jHome := [[-138.4614,3.8289,-168.1045,0.0000,74.2756,138.4614],[-464.810,-822.433,6999.000,9E9,9E9,9E9]];

    PROC main()
        ConfJ \Off;
        MoveAbsJ jHome\NoEOffs, v1000, fine, tTC\WObj:=wobj0;
        A0_PickGripperFromStorage;
        A1_LoadBeam;
        A2_PickBeamWithGripper;
        A3_BeamPlacementWithoutClamps;
        A4_LoadBeam;
        A5_PickBeamWithGripper;
        A6_BeamPlacementWithoutClamps;
        A7_PlaceGripperToStorage;
        A8_PickClampFromStorage;
        A9_PlaceClampToStructure;
        A10_PickClampFromStorage;
        A11_PlaceClampToStructure;
        A12_PickGripperFromStorage;
        A13_LoadBeam;
        A14_PickBeamWithGripper;
        A15_BeamPlacementWithClamps;
        A16_RetractGripperFromBeam;
        A17_PlaceGripperToStorage;
        A18_PickClampFromStructure;
        A19_PlaceClampToStorage;
        A20_PickClampFromStructure;
        A21_PlaceClampToStorage;
        A22_ReturnHome;
    ENDPROC
ENDMODULE
