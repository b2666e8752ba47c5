//! What differs between the desktop and the browser build, behind one set of functions: where
//! a file goes when it is saved (a file on the desktop, a download in the browser), the page's
//! address for share links, the link in the address bar, and the page's test hooks.
//!
//! On the desktop the browser parts do nothing; in the browser (`wasm32`) they go through
//! `web-sys`, `js-sys` and `rfd`'s async dialogs.

use std::path::Path;

/// True in the browser build.
pub const WEB: bool = cfg!(target_arch = "wasm32");

/// Writes `bytes` as the file `path`: atomically on the desktop; in the browser as a download
/// named after the path's file name (the browser asks where, or puts it in Downloads).
pub fn save_bytes(path: &Path, bytes: Vec<u8>) -> Result<(), String> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        airbag_core::document::io::write_atomic(path, &bytes).map_err(|e| e.to_string())
    }
    #[cfg(target_arch = "wasm32")]
    {
        let name = path.file_name().map_or_else(
            || "download".to_owned(),
            |n| n.to_string_lossy().into_owned(),
        );
        web::download(name, bytes);
        Ok(())
    }
}

/// The address share links start with: in the browser the page's own (without its
/// fragment); on the desktop `AIRBAG_SHARE_BASE` if set, else the local address the README
/// serves the web build at.
pub fn share_base() -> String {
    #[cfg(target_arch = "wasm32")]
    if let Some(base) = web::page_address() {
        return base;
    }
    std::env::var("AIRBAG_SHARE_BASE")
        .ok()
        .filter(|b| !b.trim().is_empty())
        .unwrap_or_else(|| airbag_core::document::share::DEFAULT_BASE.to_owned())
}

/// A design link in the address bar, taken once: the fragment is cleared so that a reload
/// opens the saved session rather than the link again. Always `None` on the desktop.
pub fn take_link() -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    {
        web::take_link()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        None
    }
}

/// Tells the page something (a test hook; see `app/web/index.html`): `ready` after the first
/// frame, `design` with the loaded design's name, `error` with an error shown to the user.
/// Does nothing on the desktop.
pub fn hook(kind: &str, value: &str) {
    #[cfg(target_arch = "wasm32")]
    web::hook(kind, value);
    #[cfg(not(target_arch = "wasm32"))]
    let _ = (kind, value);
}

/// Asks for a repaint when the address bar's fragment changes (a pasted link), so that
/// [`take_link`] sees it. Does nothing on the desktop.
pub fn watch_links(ctx: &egui::Context) {
    #[cfg(target_arch = "wasm32")]
    web::watch_links(ctx);
    #[cfg(not(target_arch = "wasm32"))]
    let _ = ctx;
}

/// Runs a future to its end on the page's event loop (browser only).
#[cfg(target_arch = "wasm32")]
pub fn spawn(future: impl std::future::Future<Output = ()> + 'static) {
    wasm_bindgen_futures::spawn_local(future);
}

#[cfg(target_arch = "wasm32")]
mod web {
    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::*;

    /// Offers `bytes` as a download named `name` (rfd's save dialog: a link to click).
    pub fn download(name: String, bytes: Vec<u8>) {
        super::spawn(async move {
            let handle = rfd::AsyncFileDialog::new()
                .set_file_name(&name)
                .save_file()
                .await;
            if let Some(handle) = handle {
                let _ = handle.write(&bytes).await;
            }
        });
    }

    /// The page's address without its fragment.
    pub fn page_address() -> Option<String> {
        let location = web_sys::window()?.location();
        let href = location.href().ok()?;
        Some(href.split('#').next().unwrap_or_default().to_owned())
    }

    /// The link in the fragment, if it is one, and clears the fragment.
    pub fn take_link() -> Option<String> {
        let window = web_sys::window()?;
        let location = window.location();
        let hash = location.hash().ok()?;
        if !airbag_core::document::share::is_link(&hash) {
            return None;
        }
        let path = format!(
            "{}{}",
            location.pathname().unwrap_or_default(),
            location.search().unwrap_or_default()
        );
        if let Ok(history) = window.history() {
            let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&path));
        }
        Some(hash)
    }

    /// Calls `window.airbagHook(kind, value)` when the page defines it.
    pub fn hook(kind: &str, value: &str) {
        let Some(window) = web_sys::window() else {
            return;
        };
        let Ok(f) = js_sys::Reflect::get(&window, &JsValue::from_str("airbagHook")) else {
            return;
        };
        if let Some(f) = f.dyn_ref::<js_sys::Function>() {
            let _ = f.call2(
                &JsValue::NULL,
                &JsValue::from_str(kind),
                &JsValue::from_str(value),
            );
        }
    }

    /// A `hashchange` listener that repaints (kept for the page's lifetime).
    pub fn watch_links(ctx: &egui::Context) {
        let Some(window) = web_sys::window() else {
            return;
        };
        let ctx = ctx.clone();
        let listener = Closure::<dyn FnMut()>::new(move || ctx.request_repaint());
        let _ = window
            .add_event_listener_with_callback("hashchange", listener.as_ref().unchecked_ref());
        listener.forget();
    }
}
