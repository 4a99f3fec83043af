<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: total internal reflection: looking up from inside glass, the centre pixel at the critical angle asin(1/1.5) -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="1"/>
        <rgb name="background" value="1"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="0, 0.7453559924999299, -0.6666666666666666" up="0, 1, 0"/>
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

    <!-- No light: ambient 1, so a surface shows its kd, and a ray that leaves shows the background, 1 -->

    <!-- the glass ceiling, y = 2: its normal points up, so the camera below it is inside the glass -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1000"/> <rotate x="1" angle="-90"/> <translate y="2"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>

    <!-- a floor inside the glass, y = -1, kd 0.25: what totally reflected rays see -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1000"/> <rotate x="1" angle="-90"/> <translate y="-1"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.25, 0.25, 0.25"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>
</scene>
