//! The terminal side of `tracksim drive`: raw mode and the alternate screen while driving, the
//! keyboard as an [`InputSource`], and the heads-up panel drawn in place.
//!
//! [`Terminal`] restores the terminal when dropped, on an error, and from a panic hook; Ctrl-C
//! arrives as a key in raw mode and quits like `q`.

use std::io::{self, Stdout, Write};
use std::time::Duration;

use crossterm::cursor::{Hide, MoveTo, Show};
use crossterm::event::{self, Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use crossterm::style::Print;
use crossterm::terminal::{self, Clear, ClearType, EnterAlternateScreen, LeaveAlternateScreen};
use crossterm::{execute, queue};
use drivers::interactive::{action_for_key, InputEvent, InputSource, Key};

/// The terminal in driving mode; restored when dropped.
pub struct Terminal {
    out: Stdout,
}

/// Puts the terminal back: cursor shown, main screen, cooked mode. Safe to call twice.
pub fn restore_terminal() {
    let mut out = io::stdout();
    let _ = execute!(out, Show, LeaveAlternateScreen);
    let _ = terminal::disable_raw_mode();
}

impl Terminal {
    /// Enters raw mode and the alternate screen and hides the cursor; a panic from here on
    /// restores the terminal before its message is printed.
    pub fn enter() -> io::Result<Self> {
        terminal::enable_raw_mode()?;
        let mut out = io::stdout();
        if let Err(e) = execute!(out, EnterAlternateScreen, Hide) {
            restore_terminal();
            return Err(e);
        }
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore_terminal();
            previous(info);
        }));
        Ok(Self { out })
    }

    /// Draws `lines` from the top left, clearing what was there.
    pub fn draw(&mut self, lines: &[String]) -> io::Result<()> {
        for (row, line) in lines.iter().enumerate() {
            let row = u16::try_from(row).unwrap_or(u16::MAX);
            queue!(
                self.out,
                MoveTo(0, row),
                Print(line),
                Clear(ClearType::UntilNewLine)
            )?;
        }
        queue!(self.out, Clear(ClearType::FromCursorDown))?;
        self.out.flush()
    }
}

impl Drop for Terminal {
    fn drop(&mut self) {
        restore_terminal();
    }
}

/// The key a terminal key event stands for, if it is one the key map may use.
pub fn key_of(ev: &KeyEvent) -> Option<Key> {
    if ev.kind == KeyEventKind::Release {
        return None;
    }
    Some(match ev.code {
        KeyCode::Up => Key::Up,
        KeyCode::Down => Key::Down,
        KeyCode::Left => Key::Left,
        KeyCode::Right => Key::Right,
        KeyCode::Esc => Key::Esc,
        KeyCode::Char(' ') => Key::Space,
        KeyCode::Char('c') if ev.modifiers.contains(KeyModifiers::CONTROL) => Key::CtrlC,
        KeyCode::Char(c) => Key::Char(c.to_ascii_lowercase()),
        _ => return None,
    })
}

/// The keyboard of the controlling terminal.
#[derive(Debug, Default)]
pub struct KeyboardInput;

impl KeyboardInput {
    fn drain(&mut self, out: &mut Vec<InputEvent>) -> io::Result<()> {
        while event::poll(Duration::ZERO)? {
            if let Event::Key(k) = event::read()? {
                if let Some(a) = key_of(&k).and_then(action_for_key) {
                    out.push(InputEvent::Action(a));
                }
            }
        }
        Ok(())
    }
}

impl InputSource for KeyboardInput {
    fn poll(&mut self, _sim_time_s: f64, out: &mut Vec<InputEvent>) -> io::Result<()> {
        self.drain(out)
    }

    fn wait(
        &mut self,
        _sim_time_s: f64,
        timeout: Duration,
        out: &mut Vec<InputEvent>,
    ) -> io::Result<()> {
        if event::poll(timeout)? {
            self.drain(out)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terminal_keys_map_to_the_key_map() {
        let k = |code, m| key_of(&KeyEvent::new(code, m));
        assert_eq!(k(KeyCode::Up, KeyModifiers::NONE), Some(Key::Up));
        assert_eq!(k(KeyCode::Char(' '), KeyModifiers::NONE), Some(Key::Space));
        assert_eq!(
            k(KeyCode::Char('c'), KeyModifiers::CONTROL),
            Some(Key::CtrlC)
        );
        assert_eq!(
            k(KeyCode::Char('c'), KeyModifiers::NONE),
            Some(Key::Char('c'))
        );
        assert_eq!(
            k(KeyCode::Char('Q'), KeyModifiers::SHIFT),
            Some(Key::Char('q'))
        );
        assert_eq!(k(KeyCode::F(1), KeyModifiers::NONE), None);
        let mut release = KeyEvent::new(KeyCode::Up, KeyModifiers::NONE);
        release.kind = KeyEventKind::Release;
        assert_eq!(key_of(&release), None);
    }
}
