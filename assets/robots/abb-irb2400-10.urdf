<?xml version="1.0"?>
<!-- abb-irb2400-10: kinematics from the published OPW parameter set; link geometry from the
     vendor's real meshes (see abb-irb2400-10/SOURCES.md): visual meshes as published,
     collision = boxes fitted around them by takt fit-collision (assets/robots/fit.sh). -->
<robot name="abb-irb2400-10">
  <material name="abb_orange"><color rgba="0.95 0.45 0.1 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="silver"><color rgba="0.7 0.7 0.72 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/base_link.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="-0.02250000089406967 0.0 0.1918984279036522" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.5249999910593033 0.030772045254707336 0.02220313251018524"/></geometry></collision>
    <collision><origin xyz="-0.10006233304738998 0.0 0.16652342677116394" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.6801246553659439 0.4154595136642456 0.02854686975479126"/></geometry></collision>
    <collision><origin xyz="-0.3764898180961609 0.0 0.08212497597560287" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.19471138715744019 0.4399999976158142 0.1402500318363309"/></geometry></collision>
    <collision><origin xyz="0.250237412750721 0.0 0.07612499594688416" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.10952518880367279 0.37216851115226746 0.1522499918937683"/></geometry></collision>
    <collision><origin xyz="-0.19014493748545647 0.0 0.07612499594688416" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.17797837406396866 0.5999423861503601 0.1522499918937683"/></geometry></collision>
    <collision><origin xyz="0.04715953394770622 0.0 0.08212497597560287" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.2966305986046791 0.571713387966156 0.1402500318363309"/></geometry></collision>
  </link>
  <link name="link_1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_1.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.09156347811222076 0.18250000476837158 0.6427631080150604" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.3342340290546417 0.17100000381469727 0.2619473338127136"/></geometry></collision>
    <collision><origin xyz="-0.180577103048563 0.15512874722480774 0.43694552779197693" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.1525632068514824 0.10299989581108093 0.1421089768409729"/></geometry></collision>
    <collision><origin xyz="0.09152278304100037 -0.17399999499320984 0.6427349746227264" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.3341526389122009 0.15399998426437378 0.26189106702804565"/></geometry></collision>
    <collision><origin xyz="0.15287472680211067 0.008925095200538635 0.40654274821281433" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.17007803171873093 0.503529816865921 0.21049338579177856"/></geometry></collision>
    <collision><origin xyz="-0.017203297466039658 0.027500003576278687 0.40654274821281433" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.17007804661989212 0.8330000042915344 0.21049338579177856"/></geometry></collision>
    <collision><origin xyz="-0.17012116312980652 0.030000001192092896 0.33359354734420776" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.1357576847076416 0.38600000739097595 0.06459498405456543"/></geometry></collision>
    <collision><origin xyz="-0.033228070074909 0.01892305950679959 0.20657401531934738" rpy="-0.0 -0.0 1.0471975511965976"/><geometry><box size="0.2785475676931743 0.35524945361295324 0.06314803659915924"/></geometry></collision>
    <collision><origin xyz="-0.04102215124205944 0.01445636219281191 0.269722044467926" rpy="-0.0 -0.0 1.4398966328953218"/><geometry><box size="0.40556137811226567 0.43980512748018785 0.06314802169799805"/></geometry></collision>
  </link>
  <link name="link_2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_2.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="-0.021888580173254013 -0.12531249970197678 0.14114685729146004" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.23783297091722488 0.029375001788139343 0.40396877378225327"/></geometry></collision>
    <collision><origin xyz="-0.19619008153676987 -0.038890752010047436 0.3489978760480881" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.04630081355571747 0.12655028142035007 0.7875877916812897"/></geometry></collision>
    <collision><origin xyz="-0.010986819863319397 -0.0078125 0.2506525553762913" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.32410570979118347 0.2056249976158142 0.6733051463961601"/></geometry></collision>
    <collision><origin xyz="-0.03458651155233383 0.0 0.6649941802024841" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.2769063264131546 0.17360226809978485 0.15537810325622559"/></geometry></collision>
  </link>
  <link name="link_3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_3.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.18751564621925354 0.0 0.09167004004120827" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.15296870470046997 0.20999999344348907 0.24265971034765244"/></geometry></collision>
    <collision><origin xyz="-0.058942653238773346 -0.14331093430519104 0.14520511776208878" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.31611467897892 0.05614393949508667 0.1493990570306778"/></geometry></collision>
    <collision><origin xyz="-0.12033390207216144 0.006406210362911224 0.08700482733547688" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.21033199224621058 0.24329037964344025 0.2596651576459408"/></geometry></collision>
    <collision><origin xyz="0.047931693494319916 -0.0006194896996021271 0.1009999830275774" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.12619920074939728 0.22923897951841354 0.28800004348158836"/></geometry></collision>
  </link>
  <link name="link_4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_4.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.017906256020069122 0.0 0.00014588609337806702" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.035812512040138245 0.16185401380062103 0.16170816868543625"/></geometry></collision>
    <collision><origin xyz="0.17010937631130219 5.34765231368896e-06 -8.215264283353897e-05" rpy="0.2617993877991494 -0.0 0.0"/><geometry><box size="0.26859375834465027 0.11756368634930163 0.117499025405263"/></geometry></collision>
    <collision><origin xyz="0.43870313465595245 -0.004249989986419678 2.9802322387695312e-08" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.26859375834465027 0.16649995744228363 0.14799994230270386"/></geometry></collision>
  </link>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_5.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="2.9802322387695312e-08 0.0 -2.9802322387695312e-08" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.11999993771314621 0.04199992120265961 0.11999993771314621"/></geometry></collision>
  </link>
  <link name="link_6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_6.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="-0.08187493309378624 1.7039711918890742e-08 3.988425851430265e-09" rpy="1.3089969389957472 -0.0 0.0"/><geometry><box size="0.09824991971254349 0.024904683394484078 0.02490469772266756"/></geometry></collision>
    <collision><origin xyz="-0.016374986618757248 0.0 2.980232238793034e-08" rpy="0.7853981633974483 -0.0 0.0"/><geometry><box size="0.032749973237514496 0.06296312167268592 0.06296312167268592"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.1 0 0.615" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453292519943295" upper="1.9198621771937625" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.705" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.1344640137963142" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.258 0 0.135" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.490658503988659" upper="3.490658503988659" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.497 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.085 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="0" velocity="7.853981633974483"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
