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
    <collision><origin xyz="0.04715953394770622 0.0 0.08212497597560287" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.2966305986046791 0.571713387966156 0.1402500318363309"/></geometry></collision>
    <collision><origin xyz="0.049213403000801036 0.010755939973581494 0.16652342677116394" rpy="-0.0 -0.0 0.5235987755982988"/><geometry><box size="0.35469602970692804 0.2892835438059933 0.02854686975479126"/></geometry></collision>
    <collision><origin xyz="0.250237412750721 0.0 0.07612499594688416" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.10952518880367279 0.37216851115226746 0.1522499918937683"/></geometry></collision>
    <collision><origin xyz="-0.19014493748545647 0.0 0.07612499594688416" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.17797837406396866 0.5999423861503601 0.1522499918937683"/></geometry></collision>
    <collision><origin xyz="-0.33603009581565857 0.0 0.16652342677116394" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.20818912982940674 0.4154595136642456 0.02854686975479126"/></geometry></collision>
    <collision><origin xyz="-0.4555913209915161 0.02999999839812517 0.09928248450160027" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.036508381366729736 0.11999993585050106 0.10593501478433609"/></geometry></collision>
    <collision><origin xyz="-0.358235627412796 0.0 0.08212497597560287" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.15820300579071045 0.4399999976158142 0.1402500318363309"/></geometry></collision>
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
    <collision><origin xyz="-0.021888580173254013 -0.11705078184604645 0.14114685729146004" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.23783297091722488 0.012851566076278687 0.40396877378225327"/></geometry></collision>
    <collision><origin xyz="-0.19619008153676987 -0.038890752010047436 0.3489978760480881" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.04630081355571747 0.12655028142035007 0.7875877916812897"/></geometry></collision>
    <collision><origin xyz="-0.0558308158069849 0.0 0.7038387060165405" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.23441771790385246 0.15660646557807922 0.07768905162811279"/></geometry></collision>
    <collision><origin xyz="-0.012312326580286026 -0.13173828274011612 0.07939508184790611" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.15904010087251663 0.016523435711860657 0.24910739809274673"/></geometry></collision>
    <collision><origin xyz="-0.03458651155233383 0.0 0.6261496543884277" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.2769063264131546 0.17360226809978485 0.07768905162811279"/></geometry></collision>
    <collision><origin xyz="-0.15278306603431702 -0.0201946422457695 0.26153744757175446" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.04051321744918823 0.1808607131242752 0.6515353620052338"/></geometry></collision>
    <collision><origin xyz="0.009269781410694122 -0.0078125 0.2506525553762913" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.28359250724315643 0.2056249976158142 0.6733051463961601"/></geometry></collision>
  </link>
  <link name="link_3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_3.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.047931693494319916 -0.0006194896996021271 0.1009999830275774" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.12619920074939728 0.22923897951841354 0.28800004348158836"/></geometry></collision>
    <collision><origin xyz="0.22575782239437103 -3.725290298461914e-09 0.13499990850687027" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.07648435235023499 0.20573975890874863 0.15599997341632843"/></geometry></collision>
    <collision><origin xyz="0.05150733864866197 -0.14331093430519104 0.1458674930036068" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.09521469520404935 0.05614393949508667 0.14807430654764175"/></geometry></collision>
    <collision><origin xyz="0.14927347004413605 0.0 0.09115445241332054" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.07648435235023499 0.20999999344348907 0.24162853509187698"/></geometry></collision>
    <collision><origin xyz="-0.18654999881982803 -0.14295383542776108 0.13330181688070297" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.06089998781681061 0.055429741740226746 0.1255924552679062"/></geometry></collision>
    <collision><origin xyz="-0.18606264889240265 0.006406210362911224 0.09011069126427174" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.07887449860572815 0.24329037964344025 0.25345342978835106"/></geometry></collision>
    <collision><origin xyz="-0.08089665276929736 -0.025405360931894588 0.06381597127647329" rpy="1.0471975511965976 -0.0 0.0"/><geometry><box size="0.13145749364048243 0.26995929068557467 0.153688481724402"/></geometry></collision>
    <collision><origin xyz="-0.029083942994475365 0.09299997985363007 -2.9802322387695312e-08" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.027832072228193283 0.04200004041194916 0.08178985863924026"/></geometry></collision>
  </link>
  <link name="link_4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_4.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.5009532123804092 -0.05299996957182884 -2.9802322387695312e-08" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.12009379267692566 0.0689999982714653 0.12650303542613983"/></geometry></collision>
    <collision><origin xyz="0.008953125216066837 0.0 0.0" rpy="1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.08100009972958656" length="0.017906250432133675"/></geometry></collision>
    <collision><origin xyz="0.21935156732797623 0.0 0.0" rpy="1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.05323583207218334" length="0.13429687917232513"/></geometry></collision>
    <collision><origin xyz="0.3637031614780426 -0.034204079769551754 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.15440630912780762 0.10153317637741566 0.12199974060058594"/></geometry></collision>
    <collision><origin xyz="0.08505468815565109 0.0 0.0" rpy="1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.05971508793374606" length="0.13429687917232513"/></geometry></collision>
    <collision><origin xyz="0.3491718918085098 0.04778124671429396 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.12534376978874207 0.06243748404085636 0.12199974060058594"/></geometry></collision>
    <collision><origin xyz="0.4924218952655792 0.04703124240040779 2.9802322387695312e-08" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.16115623712539673 0.06093747168779373 0.14799994230270386"/></geometry></collision>
  </link>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_5.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 1.5707963267948966 3.141592653589793"/><geometry><cylinder radius="0.06074800615656171" length="0.04199992120265961"/></geometry></collision>
  </link>
  <link name="link_6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_6.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="-0.08187493309378624 0.0 0.0" rpy="1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.012500116819101424" length="0.09824991971254349"/></geometry></collision>
    <collision><origin xyz="-0.024562479928135872 0.0 0.0" rpy="1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.017500098089929934" length="0.016374986618757248"/></geometry></collision>
    <collision><origin xyz="-0.008187493309378624 0.0 0.0" rpy="1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.03150014151633281" length="0.016374986618757248"/></geometry></collision>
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
