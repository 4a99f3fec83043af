<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: the asin mapping where n.x = 1 (the centre pixel, 33 x 33, head on) and at both poles (on the silhouette, grazing) -->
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
            <lookat origin="10, 0, 0" target="0, 0, 0" up="0, 1, 0"/>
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
        <point name="position" x="10" y="0" z="0"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the globe, seen from +x -->
    <shape type="sphere">
        <point name="center" x="0" y="0" z="0"/>
        <float name="radius" value="3"/>
        <bsdf type="phong">
            <texture type="spheremap" name="diffuse_reflectance">
                <string name="filename" value="../textures/globe.png"/>
            </texture>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>
</scene>
