//! `documentation/index.html` of each FMU: the variables (from the table) and the description;
//! for the thesis FMU also the equations, the chatter bypass, and how to use it.

use relief_valve::fmi::model_description::number;
use relief_valve::fmi::registry::Adapter;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The variable table as HTML rows.
fn variable_rows(adapter: &Adapter) -> String {
    let mut rows = String::new();
    for v in (adapter.rows)() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.vr,
            v.declared_type.unwrap_or(v.ty.name()),
            v.causality.name(),
            v.variability.name(),
            v.start.map(number).unwrap_or_default(),
            escape(v.unit.unwrap_or("")),
            escape(v.description)
        ));
    }
    format!(
        "<table><tr><th>name</th><th>value reference</th><th>type</th><th>causality</th><th>variability</th><th>start</th><th>unit</th><th>description</th></tr>\n{rows}</table>"
    )
}

/// The page of an FMU: the thesis FMU's own, or the generic one.
pub fn index_html(adapter: &Adapter) -> String {
    if adapter.model_identifier() == crate::reference::IDENTIFIER {
        thesis_html(adapter)
    } else {
        generic_html(adapter)
    }
}

fn generic_html(adapter: &Adapter) -> String {
    let d = (adapter.description)();
    let e = d.default_experiment;
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id} FMU</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:auto}} td,th{{border:1px solid #ccc;padding:2px 6px}} table{{border-collapse:collapse}}</style>
</head><body>
<h1>{name} (FMI 2.0 and FMI 3.0)</h1>
<p>{description}</p>
<h2>Variables</h2>
{rows}
<p>Default experiment: {start} → {stop}, step {step}, tolerance {tol}. Units are SI (kg, m, s);
importers may show the display units (bar, mm, l/min).</p>
</body></html>
"#,
        id = escape(d.model_identifier),
        name = escape(d.model_name),
        description = escape(d.description),
        rows = variable_rows(adapter),
        start = number(e.start_time),
        stop = number(e.stop_time),
        step = number(e.step_size),
        tol = number(e.tolerance),
    )
}

fn thesis_html(adapter: &Adapter) -> String {
    let rows = variable_rows(adapter);
    let experiment = (adapter.description)().default_experiment;
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ReliefValve FMU</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:auto}} td,th{{border:1px solid #ccc;padding:2px 6px}} table{{border-collapse:collapse}}</style>
</head><body>
<h1>ReliefValve — a hybrid pressure relief valve (FMI 2.0 and FMI 3.0, ME and CS)</h1>
<p>A spring-loaded plug (lift <i>y1</i>, velocity <i>y2</i>) above a seat, fed by a pump through a
compliance (pressure <i>y3</i>). Dimensionless model of Hős &amp; Champneys (2012) and Fotsch (2016),
with the chatter bypass of Nordmark &amp; Piiroinen (2009).</p>
<h2>Equations</h2>
<p><b>Flight</b> (off the seat):</p>
<pre>y1' = y2
y2' = −κ·y2 − (y1 + δ) + y3
y3' = β·(q − y1·√y3)</pre>
<p><b>Impact</b> when <i>y1</i> reaches 0 with <i>y2</i> &lt; 0: <i>y2</i> → −r·<i>y2</i>.</p>
<p><b>Stick</b> (resting on the seat after complete chatter): <i>y1</i> = <i>y2</i> = 0, <i>y3' = β·q</i>;
release when <i>y3</i> rises through δ, from (0, 0, δ).</p>
<p>Output <code>valve_flow</code> = y1·√y3; <code>mode</code> 0 = flight, 1 = stick, 2 = at_stop.</p>
<h2>A real valve (optional)</h2>
<p>With <code>lift_stop</code> = on (an Enumeration <code>Switch</code>, off by default: the thesis valve,
bit for bit) the plug has a lift stop at <code>y1_max</code>: an impact there reverses the velocity with
<code>r_s</code>, chatter against it is bypassed as on the seat (mirrored), and the plug rests against it
(<code>mode</code> = at_stop) until the force into it falls through zero. With s = y1/y1_max the
pressure force is f·y3, f = min(f_max, 1 + a1·s + a2·s² + a3·s³) (the cap with
<code>area_capped</code> = on), and the flow g·y1·√y3, g = 1 + c1·s + c2·s². The SI FMUs take
<code>max_lift</code> (m), <code>stop_restitution</code>, <code>area_coefficient_1..3</code>, <code>area_cap</code>
and <code>discharge_coefficient_1..2</code> (b1, b2 of Cd = b0 + b1·y + b2·y², b0 =
<code>discharge_coefficient</code>) and report <code>y1_max</code> = max_lift/x_ref. The domain (f &gt; 0 and
Cd &gt; 0 on the lift range, the polynomials only with a stop) is checked at
<code>ExitInitializationMode</code>, naming the parameter. Events at the stop are logged as
<code>stop impact</code>, <code>stop bypass</code>, <code>stop release</code> and counted by
<code>stop_impact_count</code>, <code>stop_bypass_count</code>, <code>stop_release_count</code>;
<code>impact_count</code> etc. count the seat's. Model Exchange locates the stop with the same two
indicators (the gap to the nearer surface; the release indicator of the surface the plug rests on); the
cap of f is a kink without an event there (Co-Simulation locates it). A shaped valve provides no
directional derivatives.</p>
<h2>The chatter bypass</h2>
<p>Impacts pushed onto the seat shrink by about <i>r</i> each and accumulate in finite time (complete
chatter). At each impact the bypass map <i>Q</i> predicts the end of the sequence,
<i>Δt* = (2r/a)·v/(1 − r)</i> later with pressure <i>y3 + β·q·Δt*</i>; when <i>a(Q(y)) &lt; 0</i> and the
prediction changes by less than <code>bypass_tolerance</code> between <i>a(y)</i> and <i>a(Q(y))</i>, the
plug enters stick at once (state (0, 0, y3)), which equals the prediction to the order of the map.</p>
<h2>Variables</h2>
{rows}
<p>The pressure start value follows <code>delta</code> unless it is set (the default start is the
release state (0, 0, δ)). Parameters are <i>fixed</i>: set them before leaving initialization mode.
The same value references serve both FMI versions (they are unique across all variables).</p>
<h2>How to use it</h2>
<ul>
<li><b>Co-Simulation</b>: <code>fmi2DoStep</code> runs the native event-located simulator (DOPRI5,
tolerances <code>rtol</code>/<code>atol</code>) over the step, with every impact, bypass and release inside it;
the result does not depend on the communication step. Steps must start at the FMU's time, be
positive and finite, and not pass a declared stop time. The input <code>q</code> may change between steps.</li>
<li><b>FMI 3.0 Co-Simulation</b> also declares <code>hasEventMode</code> and
<code>mightReturnEarlyFromDoStep</code>: an importer that instantiates with <code>eventModeUsed</code> and
<code>earlyReturnAllowed</code> gets <code>fmi3DoStep</code> back at each impact, bypass and release
(<code>eventHandlingNeeded</code>, <code>earlyReturn</code>, <code>lastSuccessfulTime</code>) and handles it with
<code>fmi3EnterEventMode</code> / <code>fmi3UpdateDiscreteStates</code> / <code>fmi3EnterStepMode</code>; otherwise
events are handled inside the step and the result equals the FMI 2.0 one.</li>
<li><b>Directional derivatives</b> (both versions): the analytic Jacobian of the derivatives and of
<code>valve_flow</code> with respect to the states and <code>q</code>, per mode.</li>
<li><b>Model Exchange</b>: two event indicators: the lift scaled by the last outgoing speed (flight) and
the release indicator y3 − δ (stick). The event update (<code>fmi2NewDiscreteStates</code>,
<code>fmi3UpdateDiscreteStates</code>) applies the impact, the bypass or
the release. Declare a tight tolerance (1e-10) for event-heavy runs.</li>
<li>Default experiment: 0 → {stop}, step {step}. A reference result of it from the native simulator is
in <code>extra/reference/</code>.</li>
<li>Example: <code>python -c "import fmpy; print(fmpy.simulate_fmu('ReliefValve.fmu', fmi_type='CoSimulation', output_interval=1e-3))"</code></li>
<li>Log categories: <code>logEvents</code> (every event, on with loggingOn), <code>logStatusWarning</code>,
<code>logStatusError</code>, <code>logStatusFatal</code> (on by default), <code>logAll</code> (every call; on request).</li>
</ul>
</body></html>
"#,
        stop = number(experiment.stop_time),
        step = number(experiment.step_size),
    )
}
