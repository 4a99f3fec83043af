<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: 200 point lights (written by scripts/make_mitsuba_hard_cases.py:
     a golden-angle spiral above the floor, each light 1/200 of the total intensity). Every
     hit of the Whitted tree (floor, diffuse ball, mirror ball, glass ball and what they show) sums
     all 200 lights, one shadow ray each, inside one symbolic loop: the kernel's size does not
     grow with the number of lights. The image is linear in the lights: it equals the sum of the
     renders of the scene with the lights split in two halves, to float precision; it is finite,
     and its compile and render times are printed by tests/test_mitsuba_hard_cases.py. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 3, 3" target="0, 0.5, -4" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>

    <!-- the floor, y = 0 -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="12"/> <rotate x="1" angle="-90"/> <translate z="-4"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="diffuse_ball">
        <point name="center" x="-1.6" y="0.8" z="-4"/>
        <float name="radius" value="0.8"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.4, 0.3"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="mirror_ball">
        <point name="center" x="0.3" y="0.7" z="-5"/>
        <float name="radius" value="0.7"/>
        <bsdf type="conductor">
            <string name="material" value="Al"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="glass_ball">
        <point name="center" x="1.5" y="0.6" z="-3"/>
        <float name="radius" value="0.6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>

    <!-- the lights -->
    <emitter type="point"><point name="position" x="0.200000" y="1.500000" z="-4.000000"/><rgb name="intensity" value="0.150000, 0.060000, 0.060000"/></emitter>
    <emitter type="point"><point name="position" x="-0.255432" y="1.570000" z="-3.766003"/><rgb name="intensity" value="0.045758, 0.077022, 0.147221"/></emitter>
    <emitter type="point"><point name="position" x="0.039098" y="1.640000" z="-4.445501"/><rgb name="intensity" value="0.095246, 0.139140, 0.035615"/></emitter>
    <emitter type="point"><point name="position" x="0.321956" y="1.710000" z="-3.580066"/><rgb name="intensity" value="0.126506, 0.030510, 0.112984"/></emitter>
    <emitter type="point"><point name="position" x="-0.590828" y="1.780000" z="-4.104509"/><rgb name="intensity" value="0.030917, 0.128592, 0.110491"/></emitter>
    <emitter type="point"><point name="position" x="0.559684" y="1.850000" z="-4.356025"/><rgb name="intensity" value="0.140625, 0.092577, 0.036798"/></emitter>
    <emitter type="point"><point name="position" x="-0.187203" y="1.920000" z="-3.303613"/><rgb name="intensity" value="0.074424, 0.047608, 0.147968"/></emitter>
    <emitter type="point"><point name="position" x="-0.357017" y="1.990000" z="-4.687415"/><rgb name="intensity" value="0.062346, 0.149940, 0.057714"/></emitter>
    <emitter type="point"><point name="position" x="0.774584" y="2.060000" z="-3.717123"/><rgb name="intensity" value="0.146359, 0.043996, 0.079645"/></emitter>
    <emitter type="point"><point name="position" x="-0.805826" y="2.130000" z="-3.667367"/><rgb name="intensity" value="0.034539, 0.097904, 0.137557"/></emitter>
    <emitter type="point"><point name="position" x="0.388461" y="2.200000" z="-4.830119"/><rgb name="intensity" value="0.115431, 0.124348, 0.030221"/></emitter>
    <emitter type="point"><point name="position" x="0.287063" y="2.270000" z="-3.084798"/><rgb name="intensity" value="0.107957, 0.031442, 0.130601"/></emitter>
    <emitter type="point"><point name="position" x="-0.865211" y="2.340000" z="-4.501408"/><rgb name="intensity" value="0.038087, 0.142010, 0.089902"/></emitter>
    <emitter type="point"><point name="position" x="1.014991" y="2.410000" z="-4.223143"/><rgb name="intensity" value="0.148601, 0.071857, 0.049543"/></emitter>
    <emitter type="point"><point name="position" x="-0.619433" y="2.480000" z="-3.118920"/><rgb name="intensity" value="0.055492, 0.064746, 0.149762"/></emitter>
    <emitter type="point"><point name="position" x="-0.143103" y="2.550000" z="-5.104319"/><rgb name="intensity" value="0.082289, 0.145386, 0.042325"/></emitter>
    <emitter type="point"><point name="position" x="0.878515" y="2.620000" z="-3.259587"/><rgb name="intensity" value="0.135879, 0.033574, 0.100547"/></emitter>
    <emitter type="point"><point name="position" x="-1.182206" y="2.690000" z="-3.951112"/><rgb name="intensity" value="0.030051, 0.117827, 0.122121"/></emitter>
    <emitter type="point"><point name="position" x="0.862328" y="2.760000" z="-4.858132"/><rgb name="intensity" value="0.132530, 0.105388, 0.032083"/></emitter>
    <emitter type="point"><point name="position" x="-0.057693" y="2.830000" z="-2.752334"/><rgb name="intensity" value="0.087229, 0.039480, 0.143292"/></emitter>
    <emitter type="point"><point name="position" x="-0.820508" y="2.900000" z="-4.983243"/><rgb name="intensity" value="0.051557, 0.149116, 0.069326"/></emitter>
    <emitter type="point"><point name="position" x="1.299775" y="2.970000" z="-3.825117"/><rgb name="intensity" value="0.149464, 0.053339, 0.067197"/></emitter>
    <emitter type="point"><point name="position" x="-1.101297" y="3.040000" z="-3.233746"/><rgb name="intensity" value="0.040748, 0.084949, 0.144303"/></emitter>
    <emitter type="point"><point name="position" x="0.300938" y="3.110000" z="-5.337698"/><rgb name="intensity" value="0.103169, 0.134110, 0.032721"/></emitter>
    <emitter type="point"><point name="position" x="0.696053" y="3.180000" z="-2.785294"/><rgb name="intensity" value="0.119831, 0.030000, 0.120169"/></emitter>
    <emitter type="point"><point name="position" x="-1.360717" y="3.250000" z="-4.434106"/><rgb name="intensity" value="0.032838, 0.134374, 0.102788"/></emitter>
    <emitter type="point"><point name="position" x="1.321764" y="3.320000" z="-4.610688"/><rgb name="intensity" value="0.144467, 0.084560, 0.040972"/></emitter>
    <emitter type="point"><point name="position" x="-0.572621" y="3.390000" z="-2.631751"/><rgb name="intensity" value="0.066836, 0.053649, 0.149515"/></emitter>
    <emitter type="point"><point name="position" x="-0.511052" y="3.460000" z="-5.420854"/><rgb name="intensity" value="0.069693, 0.149049, 0.051259"/></emitter>
    <emitter type="point"><point name="position" x="1.359854" y="1.530000" z="-3.285299"/><rgb name="intensity" value="0.143111, 0.039270, 0.087618"/></emitter>
    <emitter type="point"><point name="position" x="-1.510455" y="1.600000" z="-3.601849"/><rgb name="intensity" value="0.031982, 0.105765, 0.132254"/></emitter>
    <emitter type="point"><point name="position" x="0.858553" y="1.670000" z="-5.335248"/><rgb name="intensity" value="0.122450, 0.117481, 0.030069"/></emitter>
    <emitter type="point"><point name="position" x="0.273111" y="1.740000" z="-2.410846"/><rgb name="intensity" value="0.100163, 0.033708, 0.136129"/></emitter>
    <emitter type="point"><point name="position" x="-1.294306" y="1.810000" z="-5.002383"/><rgb name="intensity" value="0.042563, 0.145535, 0.081902"/></emitter>
    <emitter type="point"><point name="position" x="1.655652" y="1.880000" z="-4.137167"/><rgb name="intensity" value="0.149795, 0.064393, 0.055812"/></emitter>
    <emitter type="point"><point name="position" x="-1.144405" y="1.950000" z="-2.762932"/><rgb name="intensity" value="0.049255, 0.072229, 0.148516"/></emitter>
    <emitter type="point"><point name="position" x="0.008336" y="2.020000" z="-5.708780"/><rgb name="intensity" value="0.090293, 0.141815, 0.037893"/></emitter>
    <emitter type="point"><point name="position" x="1.163739" y="2.090000" z="-2.717147"/><rgb name="intensity" value="0.130313, 0.031358, 0.108329"/></emitter>
    <emitter type="point"><point name="position" x="-1.747504" y="2.160000" z="-4.161958"/><rgb name="intensity" value="0.030256, 0.124667, 0.115077"/></emitter>
    <emitter type="point"><point name="position" x="1.415995" y="2.230000" z="-5.074690"/><rgb name="intensity" value="0.137794, 0.097517, 0.034689"/></emitter>
    <emitter type="point"><point name="position" x="-0.322170" y="2.300000" z="-2.229066"/><rgb name="intensity" value="0.079261, 0.044247, 0.146492"/></emitter>
    <emitter type="point"><point name="position" x="-0.970454" y="2.370000" z="-5.542148"/><rgb name="intensity" value="0.058044, 0.149957, 0.062000"/></emitter>
    <emitter type="point"><point name="position" x="1.778334" y="2.440000" z="-3.512632"/><rgb name="intensity" value="0.147866, 0.047333, 0.074801"/></emitter>
    <emitter type="point"><point name="position" x="-1.659688" y="2.510000" z="-3.148275"/><rgb name="intensity" value="0.036619, 0.092966, 0.140415"/></emitter>
    <emitter type="point"><point name="position" x="0.655882" y="2.580000" z="-5.769129"/><rgb name="intensity" value="0.110857, 0.128293, 0.030850"/></emitter>
    <emitter type="point"><point name="position" x="0.719352" y="2.650000" z="-2.232931"/><rgb name="intensity" value="0.112623, 0.030562, 0.126815"/></emitter>
    <emitter type="point"><point name="position" x="-1.742908" y="2.720000" z="-4.825997"/><rgb name="intensity" value="0.035781, 0.139363, 0.094857"/></emitter>
    <emitter type="point"><point name="position" x="1.862832" y="2.790000" z="-4.574331"/><rgb name="intensity" value="0.147337, 0.076641, 0.046022"/></emitter>
    <emitter type="point"><point name="position" x="-0.995961" y="2.860000" z="-2.300570"/><rgb name="intensity" value="0.059663, 0.060339, 0.149999"/></emitter>
    <emitter type="point"><point name="position" x="-0.417800" y="2.930000" z="-5.945622"/><rgb name="intensity" value="0.077403, 0.147102, 0.045495"/></emitter>
    <emitter type="point"><point name="position" x="1.638626" y="3.000000" z="-2.835997"/><rgb name="intensity" value="0.138915, 0.035451, 0.095634"/></emitter>
    <emitter type="point"><point name="position" x="-2.014196" y="3.070000" z="-3.748975"/><rgb name="intensity" value="0.030461, 0.113344, 0.126196"/></emitter>
    <emitter type="point"><point name="position" x="1.328352" y="3.140000" z="-5.560603"/><rgb name="intensity" value="0.128890, 0.110123, 0.030986"/></emitter>
    <emitter type="point"><point name="position" x="0.075394" y="3.210000" z="-1.932558"/><rgb name="intensity" value="0.092187, 0.036980, 0.140834"/></emitter>
    <emitter type="point"><point name="position" x="-1.465639" y="3.280000" z="-5.487247"/><rgb name="intensity" value="0.047885, 0.148068, 0.074047"/></emitter>
    <emitter type="point"><point name="position" x="2.104382" y="3.350000" z="-3.892402"/><rgb name="intensity" value="0.149922, 0.057386, 0.062692"/></emitter>
    <emitter type="point"><point name="position" x="-1.638956" y="3.420000" z="-2.645813"/><rgb name="intensity" value="0.043746, 0.080030, 0.146224"/></emitter>
    <emitter type="point"><point name="position" x="0.296363" y="3.490000" z="-6.124187"/><rgb name="intensity" value="0.098291, 0.137318, 0.034392"/></emitter>
    <emitter type="point"><point name="position" x="1.226870" y="1.560000" z="-2.218206"/><rgb name="intensity" value="0.124027, 0.030189, 0.115784"/></emitter>
    <emitter type="point"><point name="position" x="-2.126183" y="1.630000" z="-4.489230"/><rgb name="intensity" value="0.031528, 0.130888, 0.107584"/></emitter>
    <emitter type="point"><point name="position" x="1.914136" y="1.700000" z="-5.084473"/><rgb name="intensity" value="0.142204, 0.089512, 0.038284"/></emitter>
    <emitter type="point"><point name="position" x="-0.684461" y="1.770000" z="-1.890139"/><rgb name="intensity" value="0.071485, 0.049832, 0.148683"/></emitter>
    <emitter type="point"><point name="position" x="-0.927944" y="1.840000" z="-6.034434"/><rgb name="intensity" value="0.065101, 0.149726, 0.055174"/></emitter>
    <emitter type="point"><point name="position" x="2.074880" y="1.910000" z="-3.119730"/><rgb name="intensity" value="0.145235, 0.042089, 0.082677"/></emitter>
    <emitter type="point"><point name="position" x="-2.141229" y="1.980000" z="-3.241621"/><rgb name="intensity" value="0.033443, 0.100931, 0.135626"/></emitter>
    <emitter type="point"><point name="position" x="1.074834" y="2.050000" z="-6.021072"/><rgb name="intensity" value="0.118173, 0.121791, 0.030036"/></emitter>
    <emitter type="point"><point name="position" x="0.577020" y="2.120000" z="-1.766830"/><rgb name="intensity" value="0.105010, 0.032186, 0.132804"/></emitter>
    <emitter type="point"><point name="position" x="-1.948448" y="2.190000" z="-5.266313"/><rgb name="intensity" value="0.039691, 0.143470, 0.086839"/></emitter>
    <emitter type="point"><point name="position" x="2.309024" y="2.260000" z="-4.385240"/><rgb name="intensity" value="0.149182, 0.068960, 0.051858"/></emitter>
    <emitter type="point"><point name="position" x="-1.452866" y="2.330000" z="-2.142803"/><rgb name="intensity" value="0.053031, 0.067558, 0.149411"/></emitter>
    <emitter type="point"><point name="position" x="-0.184533" y="2.400000" z="-6.367688"/><rgb name="intensity" value="0.085338, 0.144135, 0.040527"/></emitter>
    <emitter type="point"><point name="position" x="1.747684" y="2.470000" z="-2.367333"/><rgb name="intensity" value="0.133845, 0.032606, 0.103549"/></emitter>
    <emitter type="point"><point name="position" x="-2.408204" y="2.540000" z="-4.023497"/><rgb name="intensity" value="0.030003, 0.120506, 0.119492"/></emitter>
    <emitter type="point"><point name="position" x="1.803920" y="2.610000" z="-5.620454"/><rgb name="intensity" value="0.134635, 0.102406, 0.032958"/></emitter>
    <emitter type="point"><point name="position" x="-0.237151" y="2.680000" z="-1.570235"/><rgb name="intensity" value="0.084172, 0.041198, 0.144630"/></emitter>
    <emitter type="point"><point name="position" x="-1.476224" y="2.750000" z="-5.964882"/><rgb name="intensity" value="0.053960, 0.149563, 0.066477"/></emitter>
    <emitter type="point"><point name="position" x="2.431727" y="2.820000" z="-3.545351"/><rgb name="intensity" value="0.148978, 0.050961, 0.070061"/></emitter>
    <emitter type="point"><point name="position" x="-2.113873" y="2.890000" z="-2.684119"/><rgb name="intensity" value="0.039063, 0.088008, 0.142929"/></emitter>
    <emitter type="point"><point name="position" x="0.674147" y="2.960000" z="-6.413613"/><rgb name="intensity" value="0.106141, 0.131976, 0.031884"/></emitter>
    <emitter type="point"><point name="position" x="1.140472" y="3.030000" z="-1.750706"/><rgb name="intensity" value="0.117134, 0.030089, 0.122778"/></emitter>
    <emitter type="point"><point name="position" x="-2.375123" y="3.100000" z="-4.893750"/><rgb name="intensity" value="0.033844, 0.136378, 0.099778"/></emitter>
    <emitter type="point"><point name="position" x="2.369644" y="3.170000" z="-4.951203"/><rgb name="intensity" value="0.145681, 0.081516, 0.042803"/></emitter>
    <emitter type="point"><point name="position" x="-1.111530" y="3.240000" z="-1.683861"/><rgb name="intensity" value="0.064040, 0.056134, 0.149826"/></emitter>
    <emitter type="point"><point name="position" x="-0.749423" y="3.310000" z="-6.473533"/><rgb name="intensity" value="0.072602, 0.148428, 0.048970"/></emitter>
    <emitter type="point"><point name="position" x="2.236723" y="3.380000" z="-2.674455"/><rgb name="intensity" value="0.141617, 0.037700, 0.090683"/></emitter>
    <emitter type="point"><point name="position" x="-2.559696" y="3.450000" z="-3.463384"/><rgb name="intensity" value="0.031277, 0.108700, 0.130023"/></emitter>
    <emitter type="point"><point name="position" x="1.533853" y="1.520000" z="-6.137123"/><rgb name="intensity" value="0.124985, 0.114722, 0.030293"/></emitter>
    <emitter type="point"><point name="position" x="0.314392" y="1.590000" z="-1.372995"/><rgb name="intensity" value="0.097130, 0.034842, 0.138028"/></emitter>
    <emitter type="point"><point name="position" x="-2.017772" y="1.660000" z="-5.734531"/><rgb name="intensity" value="0.044500, 0.146622, 0.078877"/></emitter>
    <emitter type="point"><point name="position" x="2.674484" y="1.730000" z="-4.084470"/><rgb name="intensity" value="0.149970, 0.061655, 0.058375"/></emitter>
    <emitter type="point"><point name="position" x="-1.925692" y="1.800000" z="-2.120715"/><rgb name="intensity" value="0.047059, 0.075179, 0.147762"/></emitter>
    <emitter type="point"><point name="position" x="0.151336" y="1.870000" z="-6.701314"/><rgb name="intensity" value="0.093356, 0.140202, 0.036442"/></emitter>
    <emitter type="point"><point name="position" x="1.722457" y="1.940000" z="-1.894497"/><rgb name="intensity" value="0.127991, 0.030786, 0.111222"/></emitter>
    <emitter type="point"><point name="position" x="-2.706847" y="2.010000" z="-4.391126"/><rgb name="intensity" value="0.030617, 0.127123, 0.112261"/></emitter>
    <emitter type="point"><point name="position" x="2.272201" y="2.080000" z="-5.548258"/><rgb name="intensity" value="0.139583, 0.094468, 0.035949"/></emitter>
    <emitter type="point"><point name="position" x="-0.632939" y="2.150000" z="-1.309389"/><rgb name="intensity" value="0.076261, 0.046289, 0.147451"/></emitter>
    <emitter type="point"><point name="position" x="-1.357825" y="2.220000" z="-6.424110"/><rgb name="intensity" value="0.060678, 0.149995, 0.059327"/></emitter>
    <emitter type="point"><point name="position" x="2.652318" y="2.290000" z="-3.125237"/><rgb name="intensity" value="0.146981, 0.045234, 0.077785"/></emitter>
    <emitter type="point"><point name="position" x="-2.559657" y="2.360000" z="-2.847543"/><rgb name="intensity" value="0.035290, 0.096023, 0.138688"/></emitter>
    <emitter type="point"><point name="position" x="1.114553" y="2.430000" z="-6.591867"/><rgb name="intensity" value="0.113703, 0.125884, 0.030414"/></emitter>
    <emitter type="point"><point name="position" x="0.933601" y="2.500000" z="-1.322615"/><rgb name="intensity" value="0.109755, 0.031058, 0.129187"/></emitter>
    <emitter type="point"><point name="position" x="-2.509347" y="2.570000" z="-5.350250"/><rgb name="intensity" value="0.037164, 0.141040, 0.091797"/></emitter>
    <emitter type="point"><point name="position" x="2.775970" y="2.640000" z="-4.702844"/><rgb name="intensity" value="0.148165, 0.073671, 0.048164"/></emitter>
    <emitter type="point"><point name="position" x="-1.579800" y="2.710000" z="-1.594957"/><rgb name="intensity" value="0.057059, 0.063041, 0.149901"/></emitter>
    <emitter type="point"><point name="position" x="-0.461903" y="2.780000" z="-6.854233"/><rgb name="intensity" value="0.080415, 0.146087, 0.043498"/></emitter>
    <emitter type="point"><point name="position" x="2.279429" y="2.850000" z="-2.198832"/><rgb name="intensity" value="0.137077, 0.034246, 0.098677"/></emitter>
    <emitter type="point"><point name="position" x="-2.911151" y="2.920000" z="-3.787393"/><rgb name="intensity" value="0.030159, 0.116136, 0.123705"/></emitter>
    <emitter type="point"><point name="position" x="2.012359" y="2.990000" z="-6.133169"/><rgb name="intensity" value="0.131173, 0.107211, 0.031617"/></emitter>
    <emitter type="point"><point name="position" x="-0.043116" y="3.060000" z="-1.054132"/><rgb name="intensity" value="0.089122, 0.038483, 0.142395"/></emitter>
    <emitter type="point"><point name="position" x="-1.967116" y="3.130000" z="-6.211437"/><rgb name="intensity" value="0.050122, 0.148763, 0.071114"/></emitter>
    <emitter type="point"><point name="position" x="2.957708" y="3.200000" z="-3.696748"/><rgb name="intensity" value="0.149687, 0.054857, 0.065456"/></emitter>
    <emitter type="point"><point name="position" x="-2.396537" y="3.270000" z="-2.217695"/><rgb name="intensity" value="0.041855, 0.083064, 0.145081"/></emitter>
    <emitter type="point"><point name="position" x="0.565722" y="3.340000" z="-6.946177"/><rgb name="intensity" value="0.101314, 0.135372, 0.033313"/></emitter>
    <emitter type="point"><point name="position" x="1.579944" y="3.410000" z="-1.434113"/><rgb name="intensity" value="0.121459, 0.030024, 0.118517"/></emitter>
    <emitter type="point"><point name="position" x="-2.910973" y="3.480000" z="-4.828394"/><rgb name="intensity" value="0.032291, 0.133077, 0.104632"/></emitter>
    <emitter type="point"><point name="position" x="2.717824" y="1.550000" z="-5.361408"/><rgb name="intensity" value="0.143646, 0.086449, 0.039905"/></emitter>
    <emitter type="point"><point name="position" x="-1.089105" y="1.620000" z="-1.148009"/><rgb name="intensity" value="0.068595, 0.052160, 0.149245"/></emitter>
    <emitter type="point"><point name="position" x="-1.128231" y="1.690000" z="-6.850806"/><rgb name="intensity" value="0.067921, 0.149355, 0.052724"/></emitter>
    <emitter type="point"><point name="position" x="2.769324" y="1.760000" z="-2.654323"/><rgb name="intensity" value="0.143966, 0.040307, 0.085727"/></emitter>
    <emitter type="point"><point name="position" x="-2.963430" y="1.830000" z="-3.117910"/><rgb name="intensity" value="0.032493, 0.103929, 0.133577"/></emitter>
    <emitter type="point"><point name="position" x="1.595934" y="1.900000" z="-6.663268"/><rgb name="intensity" value="0.120841, 0.119151, 0.030008"/></emitter>
    <emitter type="point"><point name="position" x="0.624796" y="1.970000" z="-0.945556"/><rgb name="intensity" value="0.102024, 0.033080, 0.134895"/></emitter>
    <emitter type="point"><point name="position" x="-2.534318" y="2.040000" z="-5.837725"/><rgb name="intensity" value="0.041427, 0.144790, 0.083783"/></emitter>
    <emitter type="point"><point name="position" x="3.122761" y="2.110000" z="-4.358280"/><rgb name="intensity" value="0.149609, 0.066118, 0.054273"/></emitter>
    <emitter type="point"><point name="position" x="-2.068938" y="2.180000" z="-1.616831"/><rgb name="intensity" value="0.050666, 0.070429, 0.148905"/></emitter>
    <emitter type="point"><point name="position" x="-0.084575" y="2.250000" z="-7.167467"/><rgb name="intensity" value="0.088399, 0.142744, 0.038858"/></emitter>
    <emitter type="point"><point name="position" x="2.210711" y="2.320000" z="-1.712478"/><rgb name="intensity" value="0.131696, 0.031788, 0.106516"/></emitter>
    <emitter type="point"><point name="position" x="-3.187834" y="2.390000" z="-4.194196"/><rgb name="intensity" value="0.030111, 0.123104, 0.116785"/></emitter>
    <emitter type="point"><point name="position" x="2.491501" y="2.460000" z="-6.018024"/><rgb name="intensity" value="0.136625, 0.099392, 0.033983"/></emitter>
    <emitter type="point"><point name="position" x="-0.475840" y="2.530000" z="-0.816672"/><rgb name="intensity" value="0.081130, 0.043045, 0.145826"/></emitter>
    <emitter type="point"><point name="position" x="-1.806372" y="2.600000" z="-6.678996"/><rgb name="intensity" value="0.056457, 0.149855, 0.063689"/></emitter>
    <emitter type="point"><point name="position" x="3.153612" y="2.670000" z="-3.241890"/><rgb name="intensity" value="0.148338, 0.048686, 0.072976"/></emitter>
    <emitter type="point"><point name="position" x="-2.848240" y="2.740000" z="-2.422810"/><rgb name="intensity" value="0.037510, 0.091073, 0.141417"/></emitter>
    <emitter type="point"><point name="position" x="1.038724" y="2.810000" z="-7.098556"/><rgb name="intensity" value="0.109071, 0.129732, 0.031198"/></emitter>
    <emitter type="point"><point name="position" x="1.332083" y="2.880000" z="-1.002408"/><rgb name="intensity" value="0.114366, 0.030333, 0.125301"/></emitter>
    <emitter type="point"><point name="position" x="-3.018239" y="2.950000" z="-5.315384"/><rgb name="intensity" value="0.034997, 0.138261, 0.096742"/></emitter>
    <emitter type="point"><point name="position" x="3.125555" y="3.020000" z="-5.072804"/><rgb name="intensity" value="0.146750, 0.078494, 0.044756"/></emitter>
    <emitter type="point"><point name="position" x="-1.585795" y="3.090000" z="-1.087054"/><rgb name="intensity" value="0.061312, 0.058707, 0.149981"/></emitter>
    <emitter type="point"><point name="position" x="-0.801249" y="3.160000" z="-7.230789"/><rgb name="intensity" value="0.075557, 0.147655, 0.046788"/></emitter>
    <emitter type="point"><point name="position" x="2.783176" y="3.230000" z="-2.152318"/><rgb name="intensity" value="0.139987, 0.036267, 0.093746"/></emitter>
    <emitter type="point"><point name="position" x="-3.312127" y="3.300000" z="-3.480563"/><rgb name="intensity" value="0.030725, 0.111587, 0.127688"/></emitter>
    <emitter type="point"><point name="position" x="2.098814" y="3.370000" z="-6.629635"/><rgb name="intensity" value="0.127428, 0.111898, 0.030674"/></emitter>
    <emitter type="point"><point name="position" x="0.229499" y="3.440000" z="-0.631420"/><rgb name="intensity" value="0.094078, 0.036119, 0.139802"/></emitter>
    <emitter type="point"><point name="position" x="-2.453231" y="1.510000" z="-6.337018"/><rgb name="intensity" value="0.046557, 0.147562, 0.075881"/></emitter>
    <emitter type="point"><point name="position" x="3.399353" y="1.580000" z="-3.933659"/><rgb name="intensity" value="0.149989, 0.058992, 0.061020"/></emitter>
    <emitter type="point"><point name="position" x="-2.560202" y="1.650000" z="-1.744925"/><rgb name="intensity" value="0.044975, 0.078167, 0.146857"/></emitter>
    <emitter type="point"><point name="position" x="0.365783" y="1.720000" z="-7.403851"/><rgb name="intensity" value="0.096411, 0.138459, 0.035131"/></emitter>
    <emitter type="point"><point name="position" x="2.036467" y="1.790000" z="-1.233630"/><rgb name="intensity" value="0.125570, 0.030369, 0.114061"/></emitter>
    <emitter type="point"><point name="position" x="-3.381689" y="1.860000" z="-4.666470"/><rgb name="intensity" value="0.031132, 0.129481, 0.109386"/></emitter>
    <emitter type="point"><point name="position" x="2.953641" y="1.930000" z="-5.798890"/><rgb name="intensity" value="0.141244, 0.091406, 0.037350"/></emitter>
    <emitter type="point"><point name="position" x="-0.966004" y="2.000000" z="-0.667308"/><rgb name="intensity" value="0.073296, 0.048445, 0.148259"/></emitter>
    <emitter type="point"><point name="position" x="-1.544004" y="2.070000" z="-7.120265"/><rgb name="intensity" value="0.063390, 0.149877, 0.056733"/></emitter>
    <emitter type="point"><point name="position" x="3.256905" y="2.140000" z="-2.738029"/><rgb name="intensity" value="0.145947, 0.043253, 0.080800"/></emitter>
    <emitter type="point"><point name="position" x="-3.264641" y="2.210000" z="-2.726375"/><rgb name="intensity" value="0.034103, 0.099063, 0.136834"/></emitter>
    <emitter type="point"><point name="position" x="1.551954" y="2.280000" z="-7.154590"/><rgb name="intensity" value="0.116486, 0.123382, 0.030132"/></emitter>
    <emitter type="point"><point name="position" x="0.989720" y="2.350000" z="-0.614671"/><rgb name="intensity" value="0.106837, 0.031708, 0.131456"/></emitter>
    <emitter type="point"><point name="position" x="-3.026230" y="2.420000" z="-5.833558"/><rgb name="intensity" value="0.038684, 0.142584, 0.088732"/></emitter>
    <emitter type="point"><point name="position" x="3.481067" y="2.490000" z="-4.694388"/><rgb name="intensity" value="0.148841, 0.070744, 0.050415"/></emitter>
    <emitter type="point"><point name="position" x="-2.104427" y="2.560000" z="-1.127477"/><rgb name="intensity" value="0.054541, 0.065813, 0.149646"/></emitter>
    <emitter type="point"><point name="position" x="-0.389846" y="2.630000" z="-7.550777"/><rgb name="intensity" value="0.083452, 0.144925, 0.041623"/></emitter>
    <emitter type="point"><point name="position" x="2.694383" y="2.700000" z="-1.637734"/><rgb name="intensity" value="0.135116, 0.033187, 0.101697"/></emitter>
    <emitter type="point"><point name="position" x="-3.593585" y="2.770000" z="-3.921588"/><rgb name="intensity" value="0.030014, 0.118859, 0.121126"/></emitter>
    <emitter type="point"><point name="position" x="2.604859" y="2.840000" z="-6.492932"/><rgb name="intensity" value="0.133347, 0.104253, 0.032399"/></emitter>
    <emitter type="point"><point name="position" x="-0.237518" y="2.910000" z="-0.391180"/><rgb name="intensity" value="0.086060, 0.040121, 0.143820"/></emitter>
    <emitter type="point"><point name="position" x="-2.269494" y="2.980000" z="-6.830088"/><rgb name="intensity" value="0.052464, 0.149305, 0.068231"/></emitter>
    <emitter type="point"><point name="position" x="3.596032" y="3.050000" z="-3.444522"/><rgb name="intensity" value="0.149297, 0.052419, 0.068284"/></emitter>
    <emitter type="point"><point name="position" x="-3.035953" y="3.120000" z="-1.974416"/><rgb name="intensity" value="0.040089, 0.086116, 0.143794"/></emitter>
    <emitter type="point"><point name="position" x="0.872965" y="3.190000" z="-7.554987"/><rgb name="intensity" value="0.104309, 0.133308, 0.032383"/></emitter>
    <emitter type="point"><point name="position" x="1.762901" y="3.260000" z="-0.779413"/><rgb name="intensity" value="0.118809, 0.030016, 0.121175"/></emitter>
    <emitter type="point"><point name="position" x="-3.485681" y="3.330000" z="-5.187446"/><rgb name="intensity" value="0.033205, 0.135153, 0.101642"/></emitter>
    <emitter type="point"><point name="position" x="3.382274" y="3.400000" z="-5.483314"/><rgb name="intensity" value="0.144948, 0.083395, 0.041657"/></emitter>
    <emitter type="point"><point name="position" x="-1.496388" y="3.470000" z="-0.611664"/><rgb name="intensity" value="0.065761, 0.054587, 0.149652"/></emitter>
    <emitter type="point"><point name="position" x="-1.188849" y="1.540000" z="-7.519466"/><rgb name="intensity" value="0.070798, 0.148830, 0.050372"/></emitter>
    <emitter type="point"><point name="position" x="3.263403" y="1.610000" z="-2.202725"/><rgb name="intensity" value="0.142557, 0.038655, 0.088789"/></emitter>
    <emitter type="point"><point name="position" x="-3.630792" y="1.680000" z="-3.118328"/><rgb name="intensity" value="0.031694, 0.106891, 0.131414"/></emitter>
    <emitter type="point"><point name="position" x="2.087628" y="1.750000" z="-7.111560"/><rgb name="intensity" value="0.123429, 0.116435, 0.030136"/></emitter>
    <emitter type="point"><point name="position" x="0.564077" y="1.820000" z="-0.284920"/><rgb name="intensity" value="0.099007, 0.034124, 0.136869"/></emitter>
    <emitter type="point"><point name="position" x="-2.933709" y="1.890000" z="-6.365027"/><rgb name="intensity" value="0.043288, 0.145967, 0.080744"/></emitter>
    <emitter type="point"><point name="position" x="3.771357" y="1.960000" z="-4.238463"/><rgb name="intensity" value="0.149880, 0.063339, 0.056781"/></emitter>
    <emitter type="point"><point name="position" x="-2.627130" y="2.030000" z="-1.269032"/><rgb name="intensity" value="0.048404, 0.073351, 0.148246"/></emitter>
    <emitter type="point"><point name="position" x="0.092678" y="2.100000" z="-7.798870"/><rgb name="intensity" value="0.091463, 0.141214, 0.037322"/></emitter>
    <emitter type="point"><point name="position" x="2.504671" y="2.170000" z="-1.128306"/><rgb name="intensity" value="0.129438, 0.031121, 0.109440"/></emitter>
    <emitter type="point"><point name="position" x="-3.797085" y="2.240000" z="-4.426788"/><rgb name="intensity" value="0.030375, 0.125616, 0.114008"/></emitter>
    <emitter type="point"><point name="position" x="3.096592" y="2.310000" z="-6.256351"/><rgb name="intensity" value="0.138492, 0.096354, 0.035154"/></emitter>
    <emitter type="point"><point name="position" x="-0.761254" y="2.380000" z="-0.234300"/><rgb name="intensity" value="0.078111, 0.045013, 0.146876"/></emitter>
    <emitter type="point"><point name="position" x="-1.987734" y="2.450000" z="-7.299835"/><rgb name="intensity" value="0.059041, 0.149990, 0.060970"/></emitter>
    <emitter type="point"><point name="position" x="3.704645" y="2.520000" z="-2.906564"/><rgb name="intensity" value="0.147546, 0.046518, 0.075936"/></emitter>
    <emitter type="point"><point name="position" x="-3.479587" y="2.590000" z="-2.299273"/><rgb name="intensity" value="0.036094, 0.094135, 0.139770"/></emitter>
    <emitter type="point"><point name="position" x="1.420688" y="2.660000" z="-7.614090"/><rgb name="intensity" value="0.111951, 0.127384, 0.030665"/></emitter>
    <emitter type="point"><point name="position" x="1.397404" y="2.730000" z="-0.365820"/><rgb name="intensity" value="0.111534, 0.030733, 0.127733"/></emitter>
    <emitter type="point"><point name="position" x="-3.494439" y="2.800000" z="-5.740373"/><rgb name="intensity" value="0.036292, 0.140019, 0.093689"/></emitter>
    <emitter type="point"><point name="position" x="3.762131" y="2.870000" z="-5.079987"/><rgb name="intensity" value="0.147671, 0.075502, 0.046827"/></emitter>
    <emitter type="point"><point name="position" x="-2.049889" y="2.940000" z="-0.653666"/><rgb name="intensity" value="0.058658, 0.061362, 0.149980"/></emitter>
    <emitter type="point"><point name="position" x="-0.750835" y="3.010000" z="-7.862156"/><rgb name="intensity" value="0.078550, 0.146732, 0.044718"/></emitter>
    <emitter type="point"><point name="position" x="3.170652" y="3.080000" z="-1.653308"/><rgb name="intensity" value="0.138228, 0.034974, 0.096799"/></emitter>
    <emitter type="point"><point name="position" x="-3.933180" y="3.150000" z="-3.587577"/><rgb name="intensity" value="0.030327, 0.114418, 0.125255"/></emitter>
    <emitter type="point"><point name="position" x="2.628313" y="3.220000" z="-6.968496"/><rgb name="intensity" value="0.129774, 0.109017, 0.031209"/></emitter>
    <emitter type="point"><point name="position" x="0.067324" y="3.290000" z="-0.025649"/><rgb name="intensity" value="0.091016, 0.037538, 0.141446"/></emitter>
    <emitter type="point"><point name="position" x="-2.741192" y="3.360000" z="-6.892381"/><rgb name="intensity" value="0.048727, 0.148351, 0.072922"/></emitter>
    <emitter type="point"><point name="position" x="3.985045" y="3.430000" z="-3.718190"/><rgb name="intensity" value="0.149851, 0.056409, 0.063740"/></emitter>
</scene>
