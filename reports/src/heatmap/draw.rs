//! Drawing a heat map: the cells, the contours and their legend, and the colour bar.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::contour::contour_segments;
use super::{HeatMap, Validated, NOT_AVAILABLE};
use crate::error::ReportError;
use crate::font::FONT_FAMILY;
use crate::plot::axes::{equalize_in, tick_formatter};
use crate::plot::canvas::{
    draw_legend, legend_entry, titled, Figure, DESC_SIZE, MARGIN, TICK_SIZE, TITLE_SIZE,
    X_LABEL_AREA, Y_LABEL_AREA,
};

const BAR_WIDTH: u32 = 115;
const BAR_STEPS: usize = 128;

impl Figure for HeatMap {
    type Prepared = Validated;

    fn draw(
        &self,
        area: &DrawingArea<BitMapBackend<'_>, Shift>,
        v: &Validated,
    ) -> Result<(), ReportError> {
        let what = self.what();
        let what = what.as_str();
        let area = titled(area, &self.title, TITLE_SIZE, what)?;
        let (w, _) = area.dim_in_pixel();
        let (main, bar) = area.split_horizontally(w.saturating_sub(BAR_WIDTH));

        let nx = self.x.len();
        let mut xr = (v.x_edges[0], v.x_edges[nx]);
        let mut yr = (v.y_edges[0], v.y_edges[self.y.len()]);
        if self.equal_aspect {
            (xr, yr) = equalize_in(main.dim_in_pixel(), X_LABEL_AREA, xr, yr);
        }
        let mut chart = ChartBuilder::on(&main)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| ReportError::plot(what, e))?;
        let x_fmt = tick_formatter(xr);
        let y_fmt = tick_formatter(yr);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FONT_FAMILY, TICK_SIZE))
            .axis_desc_style((FONT_FAMILY, DESC_SIZE))
            .draw()
            .map_err(|e| ReportError::plot(what, e))?;

        let (lo, hi) = v.z_range;
        let cells = self.z.iter().enumerate().map(|(k, &z)| {
            let (j, i) = (k / nx, k % nx);
            let color = if z.is_finite() {
                self.colormap.color((z - lo) / (hi - lo))
            } else {
                NOT_AVAILABLE
            };
            Rectangle::new(
                [
                    (v.x_edges[i], v.y_edges[j]),
                    (v.x_edges[i + 1], v.y_edges[j + 1]),
                ],
                color.to_plotters().filled(),
            )
        });
        chart
            .draw_series(cells)
            .map_err(|e| ReportError::plot(what, e))?;

        let mut labelled = false;
        if v.any_missing {
            labelled = true;
            let na = NOT_AVAILABLE.to_plotters();
            legend_entry(
                &mut chart,
                "not available",
                move |(x, y)| Rectangle::new([(x, y - 6), (x + 18, y + 6)], na.filled()),
                what,
            )?;
        }
        for c in &self.contours {
            let segments = contour_segments(&self.x, &self.y, &self.z, c.level)?;
            let color = c.color.to_plotters();
            let style = color.stroke_width(2);
            chart
                .draw_series(
                    segments
                        .iter()
                        .map(|s| PathElement::new(vec![s[0], s[1]], style)),
                )
                .map_err(|e| ReportError::plot(what, e))?;
            if !c.label.is_empty() {
                labelled = true;
                legend_entry(
                    &mut chart,
                    &c.label,
                    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style),
                    what,
                )?;
            }
        }
        for m in &self.markers {
            let inside = (xr.0..=xr.1).contains(&m.x) && (yr.0..=yr.1).contains(&m.y);
            if !(m.x.is_finite() && m.y.is_finite() && inside) {
                continue;
            }
            let style = BLACK.stroke_width(3);
            chart
                .draw_series(std::iter::once(Cross::new((m.x, m.y), 9, style)))
                .map_err(|e| ReportError::plot(what, e))?;
            if !m.label.is_empty() {
                labelled = true;
                legend_entry(
                    &mut chart,
                    &m.label,
                    move |(x, y)| Cross::new((x + 9, y), 6, style),
                    what,
                )?;
            }
        }
        if labelled {
            draw_legend(&mut chart, what)?;
        }

        self.draw_colorbar(&bar, v.z_range, what)
    }

    fn pixels(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    fn prepare(&self) -> Result<Validated, ReportError> {
        self.validate()
    }
}

impl HeatMap {
    fn draw_colorbar<DB: DrawingBackend>(
        &self,
        bar: &DrawingArea<DB, Shift>,
        (lo, hi): (f64, f64),
        what: &str,
    ) -> Result<(), ReportError> {
        let mut chart = ChartBuilder::on(bar)
            .margin(MARGIN)
            .margin_left(2)
            .x_label_area_size(X_LABEL_AREA)
            .right_y_label_area_size(BAR_WIDTH.saturating_sub(45))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(|e| ReportError::plot(what, e))?;
        let fmt = tick_formatter((lo, hi));
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.colorbar_label.as_str())
            .y_label_formatter(&fmt)
            .label_style((FONT_FAMILY, TICK_SIZE))
            .axis_desc_style((FONT_FAMILY, DESC_SIZE))
            .draw()
            .map_err(|e| ReportError::plot(what, e))?;
        #[allow(clippy::cast_precision_loss)]
        let step = (hi - lo) / BAR_STEPS as f64;
        let map = self.colormap;
        let boxes = (0..BAR_STEPS).map(|k| {
            #[allow(clippy::cast_precision_loss)]
            let a = lo + step * k as f64;
            let t = (k as f64 + 0.5) / BAR_STEPS as f64;
            Rectangle::new(
                [(0.0, a), (1.0, a + step)],
                map.color(t).to_plotters().filled(),
            )
        });
        chart
            .draw_series(boxes)
            .map_err(|e| ReportError::plot(what, e))?;
        Ok(())
    }
}
