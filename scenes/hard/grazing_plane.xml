<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: rays grazing a huge lit floor toward the horizon (camera 1 above it, looking level) -->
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
        <transform name="to_world">
            <lookat origin="0, 1, 0" target="0, 1, -10" up="0, 1, 0"/>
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
        <point name="position" x="0" y="5" z="-20"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the floor, y = 0, 2000 x 2000 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1000"/> <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.4, 0.3"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>
</scene>
