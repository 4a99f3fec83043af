<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: an area light touching its receiver. A rectangle emitter (radiance
     L = 1) leans over a diffuse floor (albedo 0.8, 0.5, 0.3) like a lean-to roof: it meets the
     floor along the line x = 0, y = 0 and rises toward -x at 30 degrees, emitting down into the
     150-degree wedge between them. The camera looks into the wedge from its open side: the roof's
     underside above, the floor below, the contact line across the middle. Near the contact the
     light a floor point receives comes from ever closer (distance -> 0, the area-sampling weight
     cos cos / d^2 is unbounded) and covers most of its hemisphere: its radiance tends to
     albedo x L (1 - cos 150) / 2 = 0.933 albedo x L, and must stay finite and at most albedo x L
     (the most a Lambertian receiver reflects from an emitter of radiance L filling its
     hemisphere), and converge with spp x emitter_samples.
     tests/test_mitsuba_hard_cases.py checks it. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="16"/>
    <default name="max_depth" value="6"/>
    <default name="emitter_samples" value="1"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
        <integer name="emitter_samples" value="$emitter_samples"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="-3.5, 0.4, 0" target="0, 0.05, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>

    <!-- the floor, y = 0: x, z in [-4, 4] -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="4"/> <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.5, 0.3"/>
        </bsdf>
    </shape>

    <!-- the roof light: 2 long (x from -1.732 to 0, y from 1 to 0), 6 wide (z in [-3, 3]),
         hinged on the floor at x = 0, facing down into the wedge, normal (-0.5, -0.866, 0) -->
    <shape type="rectangle" id="roof">
        <transform name="to_world">
            <scale x="1" y="3" z="1"/> <rotate x="1" angle="90"/> <translate x="-1"/>
            <rotate z="1" angle="-30"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="1"/>
        </emitter>
    </shape>
</scene>
