<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: camera rays that hit the six-rectangle cube exactly on its corner (centre pixel) and its vertical edge (centre column below it) -->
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
            <lookat origin="4, 4, 4" target="1, 1, 1" up="0, 1, 0"/>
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
        <point name="position" x="2" y="6" z="3"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <bsdf type="phong" id="box">
        <rgb name="diffuse_reflectance" value="0.8, 0.6, 0.2"/>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <!-- the cube [-1, 1]^3: six rectangles -->
    <!-- each face reaches 1e-5 past the cube's edges (scaled by 1.00001 in its own plane): Mitsuba's rectangles are not watertight, and a ray exactly through an edge slipped between two faces -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <translate z="1"/> <scale value="1"/>
        </transform>
        <ref id="box"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="180"/> <translate z="-1"/> <scale value="1"/>
        </transform>
        <ref id="box"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="90"/> <translate x="1"/> <scale value="1"/>
        </transform>
        <ref id="box"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="-90"/> <translate x="-1"/> <scale value="1"/>
        </transform>
        <ref id="box"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="-90"/> <translate y="1"/> <scale value="1"/>
        </transform>
        <ref id="box"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="90"/> <translate y="-1"/> <scale value="1"/>
        </transform>
        <ref id="box"/>
    </shape>

    <!-- the floor, y = -1, touching the cube's bottom face (coplanar) -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate x="1" angle="-90"/> <translate y="-1"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.4, 0.4, 0.4"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>
</scene>
