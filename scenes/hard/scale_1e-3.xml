<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: a scene 1000 times smaller: the scale-1 scene with every coordinate multiplied by 0.001 (spawned-ray offsets, shadow acne) -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="0.2"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <float name="near_clip" value="1e-05"/>
        <float name="far_clip" value="10"/>
        <transform name="to_world">
            <lookat origin="0, 0.002, 0.002" target="0, 0.0005, -0.006" up="0, 1, 0"/>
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

    <emitter type="point">
        <point name="position" x="0.003" y="0.006" z="-0.002"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the floor, y = 0 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.01"/> <rotate x="1" angle="-90"/> <translate z="-0.006"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- a sphere resting on the floor (they touch at one point) -->
    <shape type="sphere">
        <point name="center" x="0" y="0.001" z="-0.006"/>
        <float name="radius" value="0.001"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.3, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="40"/>
        </bsdf>
    </shape>

    <!-- a mirror sphere -->
    <shape type="sphere">
        <point name="center" x="-0.0025" y="0.0012" z="-0.007"/>
        <float name="radius" value="0.0012"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.1, 0.1, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="80"/>
            <rgb name="reflectivity" value="0.8"/>
        </bsdf>
    </shape>

    <!-- a glass sphere -->
    <shape type="sphere">
        <point name="center" x="0.0022" y="0.0008" z="-0.005"/>
        <float name="radius" value="0.0008"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>

    <!-- a pass-through sphere -->
    <shape type="sphere">
        <point name="center" x="0.0012" y="0.0005" z="-0.003"/>
        <float name="radius" value="0.0005"/>
        <bsdf type="passthrough">
            <rgb name="transmittance" value="0.3, 0.7, 0.3"/>
            <bsdf type="phong">
                <rgb name="diffuse_reflectance" value="0.1, 0.5, 0.1"/>
                <rgb name="specular_reflectance" value="1"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
