<?xml version="1.0"?>
<!-- fanuc-r2000ic-165f: kinematics from the published OPW parameter set; link geometry from the
     vendor's real meshes (see fanuc-r2000ic-165f/SOURCES.md): visual meshes as published,
     collision = boxes fitted around them by takt fit-collision (assets/robots/fit.sh). -->
<robot name="fanuc-r2000ic-165f">
  <material name="fanuc_yellow"><color rgba="0.96 0.8 0 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="silver"><color rgba="0.7 0.7 0.72 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/base.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0.0 5.21540641784668e-08 0.28349999338388443" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.44999998807907104 0.44980229437351227 0.10500000417232513"/></geometry></collision>
    <collision><origin xyz="-0.14160588383674622 -0.019299998879432678 0.18046873807907104" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.7759882807731628 0.5746000111103058 0.10106250643730164"/></geometry></collision>
    <collision><origin xyz="-0.09080001711845398 -0.0007999986410140991 0.02842383272945881" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.8776000142097473 0.6116000115871429 0.05684766545891762"/></geometry></collision>
    <collision><origin xyz="-0.18529999256134033 -0.009470924735069275 0.09339258633553982" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.9645999670028687 0.5942581593990326 0.0730898566544056"/></geometry></collision>
  </link>
  <link name="link_1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j1.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0.24561285650298545 -0.18803096562623978 -0.13407660136458013" rpy="-0.0 0.3926990816987242 0.0"/><geometry><box size="0.2795523488766354 0.27973805367946625 0.557965106689196"/></geometry></collision>
    <collision><origin xyz="-0.02197439968585968 0.3816438913345337 -0.17300502955913544" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.6654665768146515 0.07284843921661377 0.36198994517326355"/></geometry></collision>
    <collision><origin xyz="-0.02143509827631282 -0.15858102589845657 -0.22722261221238535" rpy="-0.0 0.5235987755982988 0.0"/><geometry><box size="0.3343291150274875 0.22083817422389984 0.4921600961454363"/></geometry></collision>
    <collision><origin xyz="-0.13659314066171646 0.23594698309898376 -0.12106754630804062" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.7477747648954391 0.21854537725448608 0.4998648911714554"/></geometry></collision>
    <collision><origin xyz="0.03249858319759369 0.039256177842617035 -0.2851252853870392" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.6029971539974213 0.17483629286289215 0.17174941301345825"/></geometry></collision>
    <collision><origin xyz="0.00484311580657959 0.039256177842617035 -0.010326236486434937" rpy="-0.0 -0.0 0.0"/><geometry><box size="1.0274080038070679 0.17483626306056976 0.37784868478775024"/></geometry></collision>
  </link>
  <link name="link_2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j2.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0.061635833233594894 0.25758163362807035 0.8329946304195809" rpy="1.4398966328953218 -0.0 0.0"/><geometry><box size="0.27072832733392715 0.823055127810726 0.2501546105711213"/></geometry></collision>
    <collision><origin xyz="-0.18344605341553688 0.20094603300094604 0.010440737009048462" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.17559050768613815 0.22789216041564941 0.3420824706554413"/></geometry></collision>
    <collision><origin xyz="-0.11884970590472221 0.2599927857518196 1.0207625925540924" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.09024278074502945 0.13301460444927216 0.40138500928878784"/></geometry></collision>
    <collision><origin xyz="-0.013342786580324173 0.2487521767616272 0.124937504529953" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.16461611539125443 0.3235044479370117 0.6238750219345093"/></geometry></collision>
    <collision><origin xyz="0.13298262655735016 0.14587766759032877 0.14784137008444076" rpy="1.3089969389957472 -0.0 0.0"/><geometry><box size="0.12803474068641663 0.6518671702782239 0.33675336164622816"/></geometry></collision>
  </link>
  <link name="link_3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j3.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0.13212901336960986 0.058390776010894443 0.24768751114606857" rpy="-0.0 -0.0 0.1308996938995747"/><geometry><box size="0.4620193704984318 0.4446890443540382 0.24062497913837433"/></geometry></collision>
    <collision><origin xyz="0.18751717403475543 0.37052547440788686 0.1111120157898519" rpy="0.5917745336951203 -0.7087889533649233 -0.3987998822981549"/><geometry><box size="0.3303597461432017 0.08571974688822809 0.05955678218489624"/></geometry></collision>
    <collision><origin xyz="0.984744131565094 2.2351741776893697e-08 0.22499995678663254" rpy="0.7853981633974483 -0.0 0.0"/><geometry><box size="0.12851178646087646 0.2218103184392997 0.22181033951272394"/></geometry></collision>
    <collision><origin xyz="0.6420460045337677 0.0 0.23060353100299835" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.5568844676017761 0.1435842663049698 0.1547929346561432"/></geometry></collision>
    <collision><origin xyz="0.09668217971920967 -0.06513437256217003 0.0011875107884407043" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.38536425679922104 0.29753125458955765 0.2523750215768814"/></geometry></collision>
    <collision><origin xyz="0.06635816395282745 0.17289061099290848 -0.027312487363815308" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.47168073058128357 0.17851875722408295 0.30937501788139343"/></geometry></collision>
  </link>
  <link name="link_4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j4.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="1.0692500472068787 0.0 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.04050004482269287 0.18599997460842133 0.18499994277954102"/></geometry></collision>
    <collision><origin xyz="1.2312500476837158 -0.04691202938556671 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.28349995613098145 0.031274691224098206 0.18599997460842133"/></geometry></collision>
    <collision><origin xyz="1.2067500352859497 0.015637343749403954 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.23449993133544922 0.09382406249642372 0.12509885430335999"/></geometry></collision>
  </link>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j5.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0.045250002294778824 -0.1003125011920929 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.3165000006556511 0.09937500953674316 0.22599999606609344"/></geometry></collision>
    <collision><origin xyz="0.006999455392360687 0.0839999858289957 -2.9802322387695312e-08" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.14199893176555634 0.062000032514333725 0.13099998235702515"/></geometry></collision>
    <collision><origin xyz="0.1318418961018324 0.03218750283122063 0.0" rpy="-0.0 -0.0 0.0"/><geometry><box size="0.14331621304154396 0.16562499850988388 0.17799995839595795"/></geometry></collision>
  </link>
  <link name="link_6">
    <visual><origin xyz="-0.215 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j6.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="-0.018249999880790707 0.0 0.0" rpy="-1.5707963267948966 -0.0 1.5707963267948966"/><geometry><cylinder radius="0.08000013398434486" length="0.036500006914138794"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.67" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="0" velocity="2.2689280275926285"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.312 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.3264502315156905" effort="0" velocity="2.007128639793479"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 1.075" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.3788101090755203" upper="3.141592653589793" effort="0" velocity="2.181661564992912"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.225" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="1.28 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.181661564992912" upper="2.181661564992912" effort="0" velocity="3.141592653589793"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.215 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="4.537856055185257"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 -1.5707963267948966 0"/>
  </joint>
</robot>
